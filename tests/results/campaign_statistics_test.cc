#include "results/campaign_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ridgeline::results {
namespace {

TEST(CampaignStatisticsTest, GivenADispersedParameterThenMetricsAreBinnedAgainstIt) {
  // Given 10 flights with box height h = 0.1 k m and adjustment time 2 h s, when binned
  // into 5 equal bins over [0, 0.9], then bin b holds flights 2b and 2b + 1 with mean
  // adjustment time 2 (0.2 b + 0.05) s.
  FlightTable table;
  table.campaign = "c";
  table.variants = {"v"};
  for (int k = 0; k < 10; ++k) {
    FlightRow row;
    row.variant = "v";
    row.flight = k;
    row.outcome = FlightOutcome::kCompleted;
    row.parameters["box_height_m"] = 0.1 * k;
    row.metrics["adjustment_time_s"] = 0.2 * k;
    row.failures["crash"] = k == 9;
    table.rows.push_back(row);
  }
  const CampaignStatistics statistics = ComputeCampaignStatistics(table, 0.95, 0.95, 5);
  ASSERT_EQ(statistics.binned.size(), 1u);
  const BinnedMetric& binned = statistics.binned[0];
  EXPECT_EQ(binned.parameter, "box_height_m");
  ASSERT_EQ(binned.bins.size(), 5u);
  for (int b = 0; b < 5; ++b) {
    EXPECT_EQ(binned.bins[static_cast<std::size_t>(b)].count, 2) << b;
    EXPECT_NEAR(binned.bins[static_cast<std::size_t>(b)].mean, 2.0 * (0.2 * b + 0.05), 1e-9) << b;
  }
  ASSERT_EQ(statistics.variants.size(), 1u);
  const VariantStatistics& variant = statistics.variants[0];
  EXPECT_EQ(variant.flights, 10);
  ASSERT_EQ(variant.rates.size(), 1u);
  EXPECT_EQ(variant.rates[0].failures, 1);
  EXPECT_NEAR(variant.rates[0].upper_bound, ClopperPearsonUpper(1, 10, 0.95), 1e-15);
  EXPECT_FALSE(variant.wilks.enough);
  const nlohmann::json json = ToJson(statistics);
  EXPECT_EQ(json["variants"]["v"]["metrics"]["adjustment_time_s"]["count"], 10);
  EXPECT_EQ(json["variants"]["v"]["wilks"]["flights_needed_worst"], 59);
  EXPECT_TRUE(json["variants"]["v"]["metrics"]["adjustment_time_s"]["quantiles"][4]["upper"]
                  .is_null());  // p99 of 10: unbounded
}

TEST(CampaignStatisticsTest, FlightsThatLeftTheirWorldAreCountedApartAndInNoRate) {
  FlightTable table;
  table.campaign = "c";
  table.variants = {"v"};
  for (int k = 0; k < 10; ++k) {
    FlightRow row;
    row.variant = "v";
    row.flight = k;
    row.outcome = k < 3 ? FlightOutcome::kLeftWorld : FlightOutcome::kCompleted;
    row.metrics["min_clearance_m"] = k < 3 ? std::nan("") : 1.0 + 0.1 * k;
    row.failures["crash"] = k == 9;
    table.rows.push_back(row);
  }
  const CampaignStatistics statistics = ComputeCampaignStatistics(table, 0.95, 0.95, 5);
  const VariantStatistics& variant = statistics.variants.at(0);
  EXPECT_EQ(variant.flights, 10);
  EXPECT_EQ(variant.left_world, 3);
  ASSERT_EQ(variant.rates.size(), 1u);
  EXPECT_EQ(variant.rates[0].failures, 1);
  EXPECT_EQ(variant.rates[0].trials, 7);
  EXPECT_NEAR(variant.rates[0].upper_bound, ClopperPearsonUpper(1, 7, 0.95), 1e-15);
  EXPECT_EQ(ToJson(statistics)["variants"]["v"]["left_world"], 3);
}

}  // namespace
}  // namespace ridgeline::results
