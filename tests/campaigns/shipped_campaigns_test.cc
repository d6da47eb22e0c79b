// Every shipped campaign (campaigns/specs/*.json) flies: two flights of each
// variant through `ridgeline run`, no infrastructure error, and its gate set
// is read and judged by `ridgeline gate` (exit 0 pass, 1 fail, 2
// inconclusive; never 64 usage or 65 refused).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "campaign_test_support.h"
#include "test_paths.h"

namespace ridgeline {
namespace {

std::vector<std::string> ShippedCampaignSpecs() {
  std::vector<std::string> specs;
  for (const auto& entry : std::filesystem::directory_iterator(test::SourcePath("campaigns/specs"))) {
    if (entry.path().extension() == ".json") specs.push_back(entry.path().string());
  }
  std::sort(specs.begin(), specs.end());
  return specs;
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

TEST(ShippedCampaignsTest, TheFourCampaignsOfIssueSixAreShippedWithPidCascadeAndAutopilotAndGates) {
  std::set<std::string> names;
  for (const std::string& spec_path : ShippedCampaignSpecs()) {
    const nlohmann::json spec = ReadJson(spec_path);
    names.insert(spec.at("name").get<std::string>());
    for (const char* variant : {"pid", "cascade", "autopilot"}) {
      ASSERT_TRUE(spec.at("variants").contains(variant)) << spec_path << " lacks variant " << variant;
      EXPECT_EQ(spec["variants"][variant].at("gnc.height.controller"), variant) << spec_path;
    }
    ASSERT_TRUE(spec.contains("gates")) << spec_path;
    EXPECT_GE(spec["gates"].size(), 2u) << spec_path;
  }
  const std::set<std::string> expected = {"carton_box", "steps_and_boxes", "undulating", "windy_ridges"};
  for (const std::string& name : expected) EXPECT_EQ(names.count(name), 1u) << "missing shipped campaign " << name;
}

TEST(ShippedCampaignsTest, GivenEachShippedSpecWhenTwoFlightsPerVariantFlyThenNoInfrastructureErrorAndTheGatesGiveAVerdict) {
  for (const std::string& spec_path : ShippedCampaignSpecs()) {
    SCOPED_TRACE(spec_path);
    const nlohmann::json spec = ReadJson(spec_path);
    const test::TempPath out("shipped_" + spec.at("name").get<std::string>());

    // Given: the shipped spec. When: two flights of every variant, run from
    // the spec's folder (the DEM and scan paths are relative to it).
    const test::CommandResult run =
        test::Run("cd " + test::SourcePath("campaigns/specs") + " && " + test::RidgelineBinary() + " run " + spec_path +
                  " --flights 2 --no-progress --out " + out.str());
    ASSERT_EQ(run.exit_code, 0) << run.output;

    // Then: one record per (variant, flight), none an infrastructure error.
    std::size_t records = 0;
    for (const auto& [variant, overrides] : spec.at("variants").items()) {
      for (int flight = 0; flight < 2; ++flight) {
        char index[16];
        std::snprintf(index, sizeof index, "%06d", flight);
        const auto record_path = out.path() / "flights" / variant / (std::string(index) + ".json");
        ASSERT_TRUE(std::filesystem::exists(record_path)) << record_path;
        const nlohmann::json record = ReadJson(record_path);
        const std::string outcome = record.at("result").at("outcome").get<std::string>();
        EXPECT_NE(outcome, "infrastructure_error") << variant << " flight " << flight << ": " << record["result"].value("error", "");
        EXPECT_GT(record["result"].at("flown_s").get<double>(), 0.0) << variant << " flight " << flight;
        ++records;
      }
    }
    EXPECT_EQ(records, 2 * spec["variants"].size());

    // And: the spec's own gates are read and judged (0, 1 or 2), never refused.
    const test::CommandResult gate = test::Run(test::RidgelineBinary() + " gate " + out.str());
    EXPECT_TRUE(gate.exit_code == 0 || gate.exit_code == 1 || gate.exit_code == 2)
        << "exit " << gate.exit_code << "\n" << gate.output;
  }
}

}  // namespace
}  // namespace ridgeline
