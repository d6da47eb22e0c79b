#include "campaigns/campaign_spec.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "campaigns/spec_json.h"
#include "test_support/test_paths.h"

namespace ridgeline::campaigns {
namespace {

nlohmann::json MinimalSpec() {
  return nlohmann::json::parse(R"({
    "name": "t", "seed": 1, "flights": 2,
    "scenario": {
      "world": {"boxes": [{"center_xy_m": [4.6, 0.0], "size_m": [1.2, 0.8, 0.48]}]},
      "mission": {"start_xy_m": [0, 0], "heading_deg": 0, "speed_m_s": 0.5, "set_clearance_m": 1.9, "duration_s": 5}
    },
    "variants": {"pid": {"gnc.height.controller": "pid"}, "cascade": {}}
  })");
}

/// The single message of the SpecError `document` raises.
std::vector<std::string> Problems(const nlohmann::json& document) {
  try {
    ParseCampaignSpec(document, "spec.json");
  } catch (const SpecError& error) {
    return error.messages();
  }
  return {};
}

// Found by tests/fuzz/record_fuzzer.cc in the record reader, which shared the
// pattern: nlohmann throws out_of_range (not parse_error) for a number that
// overflows a double, which escaped as an unexpected exception.
TEST(CampaignSpecTest, GivenANumberThatOverflowsADoubleThenRefusedAsInvalidJsonNamingTheFile) {
  const std::string path = ::testing::TempDir() + "overflow_spec.json";
  std::ofstream(path) << R"({"name": "t", "seed": 1, "flights": 1e999})";
  try {
    LoadCampaignSpec(path);
    ADD_FAILURE() << "accepted";
  } catch (const SpecError& error) {
    ASSERT_EQ(error.messages().size(), 1u);
    EXPECT_NE(error.messages()[0].find(path + ": invalid JSON: "), std::string::npos) << error.messages()[0];
    EXPECT_NE(error.messages()[0].find("number overflow"), std::string::npos) << error.messages()[0];
  }
  std::remove(path.c_str());
}

TEST(CampaignSpecTest, ShippedCartonBoxSpecIsValidWithBothPaperControllers) {
  const CampaignSpec spec = LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json"));
  EXPECT_EQ(spec.name, "carton_box");
  EXPECT_EQ(spec.flights, 10);
  ASSERT_NE(spec.FindVariant("pid"), nullptr);
  ASSERT_NE(spec.FindVariant("cascade"), nullptr);
  EXPECT_EQ(spec.FindVariant("pid")->scenario.gnc.height.controller, gnc::HeightControllerKind::kPid);
  EXPECT_EQ(spec.FindVariant("cascade")->scenario.gnc.height.controller, gnc::HeightControllerKind::kCascade);
  EXPECT_DOUBLE_EQ(spec.FindVariant("pid")->scenario.vehicle.mass_kg, 1.12);
}

TEST(CampaignSpecTest, DefaultsAreFilledIntoTheResolvedScenario) {
  const CampaignSpec spec = ParseCampaignSpec(MinimalSpec(), "spec.json");
  EXPECT_DOUBLE_EQ(spec.scenario_json["vehicle"]["thrust_coefficient"].get<double>(), 1.394e-7);
  EXPECT_DOUBLE_EQ(spec.scenario_json["gnc"]["height"]["cascade"]["inner"]["kp"].get<double>(), 0.037975);
  EXPECT_EQ(spec.variants.size(), 2u);
}

TEST(CampaignSpecTest, GivenLaterFieldsAtTheirDefaultsThenTheManifestSpecOmitsThemAndKeepsTheRest) {
  // The resolved scenario, and so the manifest's spec, leaves the later
  // fields out while at their defaults; variants still override them by path.
  const CampaignSpec spec = ParseCampaignSpec(MinimalSpec(), "spec.json");
  EXPECT_FALSE(spec.scenario_json["world"].contains("surfaces"));
  EXPECT_FALSE(spec.scenario_json["gnc"]["estimator"]["raw_range"].contains("glitch_threshold_m"));
  const nlohmann::json resolved = spec.ToResolvedJson()["scenario"];
  EXPECT_FALSE(resolved["world"].contains("surfaces"));
  EXPECT_FALSE(resolved["gnc"]["estimator"]["nav_ekf"].contains("kinematic_consistency_gating"));
  EXPECT_FALSE(resolved["gnc"]["estimator"]["nav_ekf"].contains("kinematic_recovery_time_s"));
  EXPECT_FALSE(resolved["gnc"]["estimator"]["nav_ekf"].contains("kinematic_recovery_min_speed_m_s"));
  EXPECT_FALSE(resolved["gnc"]["estimator"]["raw_range"].contains("glitch_threshold_m"));
  EXPECT_FALSE(resolved["gnc"]["estimator"]["raw_range"].contains("glitch_samples"));
  EXPECT_TRUE(resolved["gnc"]["estimator"]["nav_ekf"].contains("stuck_samples"));
  nlohmann::json document = MinimalSpec();
  document["scenario"]["world"]["surfaces"] =
      nlohmann::json::parse(R"([{"kind": "canopy", "x_range_m": [1, 2], "y_range_m": [-1, 1]}])");
  document["scenario"]["gnc"] = nlohmann::json::parse(R"({"estimator": {"raw_range": {"glitch_threshold_m": 2.0}}})");
  const nlohmann::json used = ParseCampaignSpec(document, "spec.json").ToResolvedJson()["scenario"];
  EXPECT_EQ(used["world"]["surfaces"].size(), 1u);
  EXPECT_EQ(used["gnc"]["estimator"]["raw_range"]["glitch_threshold_m"].get<double>(), 2.0);
  document = MinimalSpec();
  document["variants"]["pid"]["gnc.estimator.nav_ekf.kinematic_consistency_gating"] = true;
  document["variants"]["pid"]["gnc.estimator.raw_range.glitch_samples"] = 5;
  const CampaignSpec overridden = ParseCampaignSpec(document, "spec.json");
  const VariantSpec& pid = *overridden.FindVariant("pid");
  EXPECT_TRUE(pid.scenario.gnc.estimator.nav_ekf.range.kinematic_consistency_gating);
  EXPECT_EQ(pid.scenario.gnc.estimator.raw_range.glitch_samples, 5);
  EXPECT_FALSE(overridden.FindVariant("cascade")->scenario.gnc.estimator.nav_ekf.range.kinematic_consistency_gating);
}

TEST(CampaignSpecTest, GivenMissingFieldThenErrorNamesFileAndPath) {
  nlohmann::json document = MinimalSpec();
  document["scenario"]["mission"].erase("set_clearance_m");
  const auto problems = Problems(document);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "spec.json: /scenario/mission/set_clearance_m: missing required field");
}

TEST(CampaignSpecTest, GivenMistypedFieldNameThenItIsRefusedAsUnknown) {
  nlohmann::json document = MinimalSpec();
  document["scenario"]["vehicle"] = {{"mass_kgg", 1.2}};
  const auto problems = Problems(document);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("spec.json: /scenario/vehicle/mass_kgg: unknown field"), std::string::npos);
}

TEST(CampaignSpecTest, GivenWrongTypeThenErrorSaysWhatWasExpectedAndFound) {
  nlohmann::json document = MinimalSpec();
  document["scenario"]["mission"]["speed_m_s"] = "fast";
  const auto problems = Problems(document);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "spec.json: /scenario/mission/speed_m_s: expected a number, found string \"fast\"");
}

TEST(CampaignSpecTest, GivenNegativeCountOrOutOfRangeValueThenRefusedWithPath) {
  nlohmann::json document = MinimalSpec();
  document["flights"] = -3;
  document["scenario"]["world"]["octomap_resolution_m"] = -0.05;
  const auto problems = Problems(document);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("/flights: expected an integer in [1, 10000000], found number -3"), std::string::npos);
  EXPECT_NE(problems[1].find("/scenario/world/octomap_resolution_m: expected a number in [0.005, 1], found -0.05"),
            std::string::npos);
}

TEST(CampaignSpecTest, GivenVariantWithUnknownPathOrWrongTypeThenRefused) {
  nlohmann::json document = MinimalSpec();
  document["variants"]["pid"] = {{"gnc.heigth.controller", "pid"}};
  document["variants"]["cascade"] = {{"mission.speed_m_s", "slow"}};
  const auto problems = Problems(document);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("/variants/cascade/mission.speed_m_s: expected the type of number"), std::string::npos);
  EXPECT_NE(problems[1].find("/variants/pid/gnc.heigth.controller: unknown scenario path"), std::string::npos);
}

TEST(CampaignSpecTest, GivenVariantNamingUnknownControllerThenRefused) {
  nlohmann::json document = MinimalSpec();
  document["variants"]["pid"] = {{"gnc.height.controller", "pdi"}};
  const auto problems = Problems(document);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("/variants/pid: makes the scenario invalid"), std::string::npos);
  EXPECT_NE(problems[0].find(
                "/scenario/gnc/height/controller: expected one of \"pid\", \"cascade\", \"autopilot\", found string "
                "\"pdi\""),
            std::string::npos);
}

TEST(CampaignSpecTest, GivenUnreadableOrMalformedFileThenRefusedWithFileName) {
  EXPECT_THROW(LoadCampaignSpec("/nonexistent/spec.json"), SpecError);
  try {
    LoadCampaignSpec(test::SourcePath("tests/campaigns/data/bad_json.json"));
    FAIL() << "expected SpecError";
  } catch (const SpecError& error) {
    EXPECT_NE(std::string(error.what()).find("bad_json.json: invalid JSON"), std::string::npos);
  }
}

}  // namespace
}  // namespace ridgeline::campaigns

namespace ridgeline::campaigns {
namespace {

TEST(CampaignSpecTest, GivenFieldsOmittedAtTheirDefaultsThenTheResolvedScenarioLeavesThemOutAndVariantsCanSetThem) {
  nlohmann::json document = MinimalSpec();
  document["variants"]["beam"] = {{"gnc.estimator.range_tilt_correction", "beam"},
                                  {"sensors.rangefinder.spurious_max_m", 0.3}};
  document["dispersions"] = {
      {"sensors.rangefinder.spurious_max_m", {{"kind", "uniform"}, {"low", 0.2}, {"high", 0.4}}}};
  document["variants"]["beam"].erase("sensors.rangefinder.spurious_max_m");
  const CampaignSpec spec = ParseCampaignSpec(document, "spec.json");
  // At their defaults the new fields are not written (records stay as before they existed).
  EXPECT_FALSE(spec.scenario_json["gnc"]["estimator"].contains("range_tilt_correction"));
  EXPECT_FALSE(spec.scenario_json["sensors"]["rangefinder"].contains("spurious_max_m"));
  for (const VariantSpec& variant : spec.variants) {
    if (variant.name != "beam") continue;
    EXPECT_EQ(variant.scenario_json["gnc"]["estimator"]["range_tilt_correction"], "beam");
    EXPECT_EQ(variant.scenario.gnc.estimator.range_tilt_correction, gnc::RangeTiltCorrection::kBeam);
  }
  // A wrong type is still refused against the default's type.
  document["variants"]["beam"]["gnc.estimator.range_tilt_correction"] = 3;
  const std::vector<std::string> problems = Problems(document);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("gnc.estimator.range_tilt_correction: expected the type of"), std::string::npos)
      << problems[0];
}

}  // namespace
}  // namespace ridgeline::campaigns
