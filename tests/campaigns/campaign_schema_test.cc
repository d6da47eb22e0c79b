// The JSON Schema (campaigns/schema/campaign.schema.json) and the C++ spec
// reader agree: shipped specs pass both, malformed ones fail both, and every
// field the schema names is a field the reader knows. The schema side runs
// the Debian python3-jsonschema validator through check_schema.py.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "campaigns/campaign_spec.h"
#include "campaigns/dispersion.h"
#include "campaigns/spec_json.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

const std::string kSchema = test::SourcePath("campaigns/schema/campaign.schema.json");

test::CommandResult SchemaCheck(const std::string& files) {
  return test::Run("/usr/bin/python3 " + test::SourcePath("campaigns/schema/check_schema.py") + " " + kSchema + " " +
                   files);
}

std::vector<std::string> ShippedSpecs() {
  std::vector<std::string> specs;
  for (const auto& entry : std::filesystem::directory_iterator(test::SourcePath("campaigns/specs"))) {
    if (entry.path().extension() == ".json") specs.push_back(entry.path().string());
  }
  std::sort(specs.begin(), specs.end());
  return specs;
}

TEST(CampaignSchemaTest, ShippedSpecsAndTheirResolvedFormsPassTheSchemaAndTheReader) {
  const test::TempPath resolved_dir("schema_resolved");
  std::filesystem::create_directories(resolved_dir.path());
  std::vector<std::string> specs = ShippedSpecs();
  specs.push_back(test::SmallCampaign());
  ASSERT_GE(specs.size(), 2u);
  std::string files;
  for (const std::string& spec_path : specs) {
    const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);  // throws if refused
    const std::string resolved = (resolved_dir.path() / (spec.name + ".resolved.json")).string();
    std::ofstream(resolved) << spec.ToResolvedJson().dump(2);
    files += " " + spec_path + " " + resolved;
  }
  const auto result = SchemaCheck(files);
  EXPECT_EQ(result.exit_code, 0) << result.output;
}

TEST(CampaignSchemaTest, MalformedSpecsFailTheSchemaAndTheReaderAtTheSamePath) {
  const test::TempPath dir("schema_malformed");
  std::filesystem::create_directories(dir.path());
  std::filesystem::copy_file(test::SourcePath("tests/campaigns/data/headings.csv"), dir.path() / "headings.csv");
  const nlohmann::json good = nlohmann::json::parse(test::ReadFile(test::SmallCampaign()));
  struct Case {
    std::string name;
    std::function<void(nlohmann::json&)> change;
    std::string path;  // JSON path both must name
  };
  const std::vector<Case> cases = {
      {"negative_count", [](nlohmann::json& s) { s["flights"] = -1; }, "/flights"},
      {"string_seed", [](nlohmann::json& s) { s["seed"] = "x"; }, "/seed"},
      {"unknown_top_level", [](nlohmann::json& s) { s["flight"] = 3; }, "/"},  // the schema names the parent
      {"bad_kind", [](nlohmann::json& s) { s["dispersions"]["mission.speed_m_s"]["kind"] = "gauss"; },
       "/dispersions/mission.speed_m_s"},
      {"missing_bound", [](nlohmann::json& s) { s["dispersions"]["mission.speed_m_s"].erase("high"); },
       "/dispersions/mission.speed_m_s"},
      {"string_bound", [](nlohmann::json& s) { s["dispersions"]["mission.speed_m_s"]["low"] = "1"; },
       "/dispersions/mission.speed_m_s"},
      {"extra_key", [](nlohmann::json& s) { s["dispersions"]["mission.speed_m_s"]["mean"] = 1; },
       "/dispersions/mission.speed_m_s"},
      {"negative_sigma", [](nlohmann::json& s) { s["dispersions"]["vehicle.mass_kg"]["standard_deviation"] = -1; },
       "/dispersions/vehicle.mass_kg"},
      {"missing_mission", [](nlohmann::json& s) { s["scenario"].erase("mission"); }, "/scenario"},
      {"bad_design", [](nlohmann::json& s) { s["design"] = "latin"; }, "/design"},
      {"bad_variant_name", [](nlohmann::json& s) { s["variants"]["no spaces"] = nlohmann::json::object(); },
       "/variants"},
  };
  std::string files;
  for (const Case& c : cases) {
    nlohmann::json spec = good;
    c.change(spec);
    const std::string path = (dir.path() / (c.name + ".json")).string();
    std::ofstream(path) << spec.dump(2);
    files += " " + path;
  }
  const auto schema = SchemaCheck(files);  // one validator process for every case
  EXPECT_EQ(schema.exit_code, 1) << schema.output;
  for (const Case& c : cases) {
    const std::string path = (dir.path() / (c.name + ".json")).string();
    EXPECT_NE(schema.output.find(path + ": " + c.path), std::string::npos)
        << c.name << ": the schema accepted it: " << schema.output;
    try {
      campaigns::LoadCampaignSpec(path);
      ADD_FAILURE() << c.name << ": the reader accepted it";
    } catch (const campaigns::SpecError& error) {
      EXPECT_NE(std::string(error.what()).find(path + ": " + c.path), std::string::npos)
          << c.name << ": " << error.what();
    }
  }
}

/// Every property the schema lists under `schema_node` exists in `resolved` (recursively for objects).
void ExpectSchemaFieldsKnown(const nlohmann::json& schema_node, const nlohmann::json& resolved,
                             const std::string& where) {
  if (!schema_node.contains("properties")) return;
  for (const auto& [key, child] : schema_node["properties"].items()) {
    ASSERT_TRUE(resolved.contains(key)) << "the schema names " << where << "/" << key
                                        << ", the reader does not know it";
    if (child.is_object() && child.value("type", "") == "object")
      ExpectSchemaFieldsKnown(child, resolved[key], where + "/" + key);
  }
}

TEST(CampaignSchemaTest, EveryScenarioFieldTheSchemaNamesIsOneTheReaderKnows) {
  const nlohmann::json schema = nlohmann::json::parse(test::ReadFile(kSchema));
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(test::SmallCampaign());
  // Every field the reader knows, those left out at their defaults included.
  const nlohmann::json known = campaigns::ToJsonWithDefaults(spec.variants.front().scenario);
  ExpectSchemaFieldsKnown(schema["$defs"]["scenario"], known, "/scenario");
  ExpectSchemaFieldsKnown(schema["$defs"]["scenario"]["properties"]["world"]["properties"]["boxes"]["items"],
                          known["world"]["boxes"][0], "/scenario/world/boxes/0");
  // And the dispersion kinds are the reader's: the same names as DispersionKind's table.
  std::vector<std::string> table;
  for (const auto& [kind, name] : EnumNames(campaigns::DispersionKind{})) table.emplace_back(name);
  EXPECT_EQ(schema["$defs"]["dispersion"]["properties"]["kind"]["enum"].get<std::vector<std::string>>(), table);
  std::vector<std::string> designs;
  for (const auto& [design, name] : EnumNames(campaigns::SamplingDesign{})) designs.emplace_back(name);
  EXPECT_EQ(schema["properties"]["design"]["enum"].get<std::vector<std::string>>(), designs);
  for (const nlohmann::json& kind : schema["$defs"]["dispersion"]["properties"]["kind"]["enum"]) {
    nlohmann::json document = nlohmann::json::parse(test::ReadFile(test::SmallCampaign()));
    document["dispersions"] = {{"mission.speed_m_s", {{"kind", kind}}}};
    try {
      campaigns::ParseCampaignSpec(document, "spec.json");
    } catch (const campaigns::SpecError& error) {
      EXPECT_EQ(std::string(error.what()).find("/kind: expected one of"), std::string::npos)
          << kind << ": " << error.what();
    }
  }
}

}  // namespace
}  // namespace ridgeline
