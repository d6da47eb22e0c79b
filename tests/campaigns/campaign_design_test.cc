// The spec's "design" (campaigns/sampling_design.h) as CampaignSpec reads and draws it.
#include <gtest/gtest.h>

#include <set>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "test_support/test_paths.h"

namespace ridgeline::campaigns {
namespace {

nlohmann::json DesignSpec(const nlohmann::json& design, int flights) {
  nlohmann::json document = nlohmann::json::parse(R"({
    "name": "t", "seed": 5, "flights": 2,
    "scenario": {
      "world": {"boxes": [{"center_xy_m": [4.6, 0.0], "size_m": [1.2, 0.8, 0.48]}]},
      "mission": {"start_xy_m": [0, 0], "heading_deg": 0, "speed_m_s": 0.5, "set_clearance_m": 1.9, "duration_s": 5}
    },
    "dispersions": {
      "mission.speed_m_s": {"kind": "uniform", "low": 0.4, "high": 0.6},
      "vehicle.mass_kg": {"kind": "normal", "mean": 1.12, "standard_deviation": 0.02}
    }
  })");
  document["flights"] = flights;
  if (!design.is_null()) document["design"] = design;
  return document;
}

std::vector<std::string> Problems(const nlohmann::json& document) {
  try {
    ParseCampaignSpec(document, "spec.json");
  } catch (const SpecError& error) {
    return error.messages();
  }
  return {};
}

TEST(CampaignDesignTest, RandomIsTheDefaultAndLeavesTheResolvedSpecAndDrawsAsBefore) {
  const CampaignSpec implicit = ParseCampaignSpec(DesignSpec(nullptr, 8), "spec.json");
  const CampaignSpec explicit_random = ParseCampaignSpec(DesignSpec("random", 8), "spec.json");
  EXPECT_EQ(implicit.design, SamplingDesign::kRandom);
  EXPECT_FALSE(implicit.ToResolvedJson().contains("design"));
  EXPECT_EQ(implicit.ToResolvedJson(), explicit_random.ToResolvedJson());
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(DrawParameters(implicit, k),
              DrawAllDispersions(implicit.dispersions, {}, implicit.seed, static_cast<std::uint64_t>(k)));
  }
  EXPECT_EQ(ParseCampaignSpec(DesignSpec("lhs", 8), "spec.json").ToResolvedJson()["design"], "lhs");
}

TEST(CampaignDesignTest, LhsDrawsOneFlightPerStratumOfEachMarginal) {
  const CampaignSpec spec = ParseCampaignSpec(DesignSpec("lhs", 50), "spec.json");
  std::set<int> speed_strata, mass_strata;
  for (int k = 0; k < 50; ++k) {
    const nlohmann::json parameters = DrawParameters(spec, k);
    speed_strata.insert(static_cast<int>((parameters["mission.speed_m_s"].get<double>() - 0.4) / 0.2 * 50));
    // Normal: Phi((x - mean) / sd) is the stratified coordinate.
    const double z = (parameters["vehicle.mass_kg"].get<double>() - 1.12) / 0.02;
    mass_strata.insert(static_cast<int>(0.5 * std::erfc(-z / std::sqrt(2.0)) * 50));
  }
  EXPECT_EQ(speed_strata.size(), 50U);
  EXPECT_EQ(mass_strata.size(), 50U);
}

TEST(CampaignDesignTest, BadDesignsAreRefusedNamingTheFileAndPath) {
  auto first = [](const nlohmann::json& document) {
    const std::vector<std::string> problems = Problems(document);
    return problems.empty() ? std::string("accepted") : problems[0];
  };
  EXPECT_EQ(first(DesignSpec("latin", 8)),
            "spec.json: /design: expected one of \"random\", \"lhs\", \"sobol\", \"saltelli\", \"morris\", found "
            "string \"latin\"");
  EXPECT_EQ(first(DesignSpec(3, 8)).rfind("spec.json: /design: expected one of", 0), 0U);
  // Two dispersions: saltelli flies blocks of 4, morris of 3.
  EXPECT_EQ(first(DesignSpec("saltelli", 10)),
            "spec.json: /flights: design saltelli over 2 dispersions flies blocks of 4 flights; expected a multiple "
            "of 4, found 10");
  EXPECT_EQ(first(DesignSpec("morris", 10)).rfind("spec.json: /flights: design morris", 0), 0U);
  EXPECT_EQ(first(DesignSpec("saltelli", 12)), "accepted");
  nlohmann::json correlated = DesignSpec("saltelli", 12);
  correlated["correlations"] = {
      {{"paths", {"mission.speed_m_s", "vehicle.mass_kg"}}, {"matrix", {{1, 0.5}, {0.5, 1}}}}};
  EXPECT_EQ(first(correlated).rfind("spec.json: /correlations: design saltelli needs independent dispersions", 0), 0U);
  correlated["design"] = "sobol";
  EXPECT_EQ(first(correlated), "accepted");
  nlohmann::json none = DesignSpec("lhs", 8);
  none.erase("dispersions");
  EXPECT_EQ(first(none).rfind("spec.json: /design: design lhs needs at least one random dispersion", 0), 0U);
}

TEST(CampaignDesignTest, FlightsOverrideOfADesignDefinedOverTheDeclaredCountIsRefused) {
  const CampaignSpec spec = ParseCampaignSpec(DesignSpec("lhs", 8), "spec.json");
  RunOptions options;
  options.output_directory = ::testing::TempDir() + "design_flights_override";
  options.flights = 4;
  try {
    RunCampaign(spec, options);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("--flights 4: design lhs of spec.json is defined over its 8 declared"),
              std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(options.output_directory));
}

TEST(CampaignDesignTest, TheShippedSensitivityCampaignIsAWholeSaltelliDesign) {
  const CampaignSpec spec = LoadCampaignSpec(test::SourcePath("campaigns/specs/designs/carton_box_sensitivity.json"));
  EXPECT_EQ(spec.design, SamplingDesign::kSaltelli);
  const std::vector<std::string> factors = DesignFactors(spec.dispersions);
  ASSERT_EQ(factors.size(), 4U);
  EXPECT_EQ(spec.flights % SaltelliBlock(4), 0);
  // Flight 2 (A_B^0) differs from flight 0 (A) in the first factor only.
  const nlohmann::json a = DrawParameters(spec, 0), ab0 = DrawParameters(spec, 2);
  EXPECT_NE(a[factors[0]], ab0[factors[0]]);
  for (std::size_t i = 1; i < factors.size(); ++i) EXPECT_EQ(a[factors[i]], ab0[factors[i]]) << factors[i];
}

}  // namespace
}  // namespace ridgeline::campaigns
