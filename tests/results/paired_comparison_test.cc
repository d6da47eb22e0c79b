#include "results/paired_comparison.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/random_stream.h"

namespace ridgeline::results {
namespace {

TEST(PairedComparisonTest, WilcoxonMatchesPublishedExample) {
  // Darwin's paired maize heights (cross - self, eighths of an inch), the
  // classic example: W- = 24 and the exact two-sided p = 0.041259765625
  // (scipy.stats.wilcoxon gives statistic=24.0, pvalue=0.04126).
  const std::vector<double> d = {6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};
  const WilcoxonResult result = WilcoxonSignedRank(d);
  EXPECT_EQ(result.n, 15);
  EXPECT_DOUBLE_EQ(result.w_minus, 24.0);
  EXPECT_DOUBLE_EQ(result.w_plus, 120.0 - 24.0);
  EXPECT_TRUE(result.exact);
  EXPECT_NEAR(result.p_value, 0.041259765625, 1e-12);
}

TEST(PairedComparisonTest, WilcoxonNormalApproximationWithTies) {
  // Ties force the normal approximation. d = 1,1,1,1,2,2,-3 (7 non-zero, one zero dropped):
  // ranks 2.5 x4, 5.5 x2, 7; W+ = 21, W- = 7; var = 7*8*15/24 - (4^3-4 + 2^3-2)/48 = 35 - 1.375.
  const WilcoxonResult result = WilcoxonSignedRank({1, 1, 0, 1, 1, 2, 2, -3});
  EXPECT_EQ(result.n, 7);
  EXPECT_DOUBLE_EQ(result.w_plus, 21.0);
  EXPECT_FALSE(result.exact);
  const double z = (21.0 - 14.0 - 0.5) / std::sqrt(35.0 - 66.0 / 48.0);
  EXPECT_NEAR(result.p_value, std::erfc(z / std::sqrt(2.0)), 1e-12);
}

TEST(PairedComparisonTest, McNemarExactMatchesHandComputedBinomial) {
  // b = 1, c = 9: p = 2 (C(10,0) + C(10,1)) / 2^10 = 22 / 1024.
  EXPECT_NEAR(McNemarExactP(1, 9), 22.0 / 1024.0, 1e-12);
  EXPECT_NEAR(McNemarExactP(9, 1), 22.0 / 1024.0, 1e-12);
  EXPECT_EQ(McNemarExactP(0, 0), 1.0);
  EXPECT_EQ(McNemarExactP(5, 5), 1.0);
}

std::vector<FlightRow> Rows(const std::string& variant, const std::vector<double>& values,
                            const std::vector<bool>& crashed) {
  std::vector<FlightRow> rows;
  for (std::size_t i = 0; i < values.size(); ++i) {
    FlightRow row;
    row.variant = variant;
    row.flight = static_cast<long>(i);
    row.outcome = FlightOutcome::kCompleted;
    row.metrics["x"] = values[i];
    row.failures["crash"] = crashed[i];
    rows.push_back(row);
  }
  return rows;
}

std::vector<const FlightRow*> Pointers(const std::vector<FlightRow>& rows) {
  std::vector<const FlightRow*> pointers;
  pointers.reserve(rows.size());
  for (const FlightRow& row : rows) pointers.push_back(&row);
  return pointers;
}

TEST(PairedComparisonTest, GivenCommonNoiseAndAShiftThenThePairedIntervalIsTightAroundTheShift) {
  // Given 40 flights whose metric is large common noise (sd 1) plus 0.1 in the
  // candidate, when compared paired, then the mean difference is exactly 0.1 and its
  // interval excludes zero, although the unpaired means are far noisier.
  RandomStream stream(5, 0, "test.crn");
  std::vector<double> a;
  std::vector<double> b;
  for (int i = 0; i < 40; ++i) {
    const double common = stream.Normal();
    const double own = 0.01 * stream.Normal();
    a.push_back(common);
    b.push_back(common + 0.1 + own);
  }
  const std::vector<bool> none(40, false);
  std::vector<bool> some(40, false);
  some[3] = some[9] = some[20] = true;
  const auto rows_a = Rows("a", a, none);
  const auto rows_b = Rows("b", b, some);
  const ComparisonReport report = ComparePaired(Pointers(rows_a), Pointers(rows_b), "a", "b", 1);
  ASSERT_EQ(report.metrics.size(), 1u);
  const MetricComparison& x = report.metrics[0];
  EXPECT_EQ(x.pairs, 40);
  EXPECT_NEAR(x.mean_difference, 0.1, 0.01);
  EXPECT_GT(x.mean_interval.lower, 0.09);
  EXPECT_LT(x.mean_interval.upper, 0.11);
  EXPECT_GT(x.median_interval.lower, 0.08);
  EXPECT_LT(x.wilcoxon.p_value, 1e-6);
  ASSERT_EQ(report.failures.size(), 1u);
  EXPECT_EQ(report.failures[0].candidate_only, 3);
  EXPECT_EQ(report.failures[0].both_pass, 37);
  EXPECT_NEAR(report.failures[0].mcnemar_p, 0.25, 1e-12);  // 2 * (1/8)
}

TEST(PairedComparisonTest, CampaignsWithDifferentSeedsOrSpecsAreRefused) {
  FlightTable a;
  a.seed = 1;
  a.spec_json = "{}";
  a.variants = {"v"};
  a.rows = Rows("v", {1.0, 2.0}, {false, false});
  FlightTable b = a;
  b.seed = 2;
  EXPECT_THROW(CompareCampaigns(a, b), InputError);
  b.seed = 1;
  b.spec_json = "{\"x\":1}";
  EXPECT_THROW(CompareCampaigns(a, b), InputError);
  b.spec_json = a.spec_json;
  EXPECT_EQ(CompareCampaigns(a, b).size(), 1u);
}

TEST(PairedComparisonTest, APairWithAFlightThatLeftItsWorldComparesNothing) {
  // Flights 1 and 3 of the candidate left their world: of 5 pairs, 3 remain,
  // and the candidate's marked crash on flight 3 is nobody's failure.
  auto rows_a = Rows("a", {1.0, 2.0, 3.0, 4.0, 5.0}, std::vector<bool>(5, false));
  auto rows_b = Rows("b", {1.5, 2.5, 3.5, 4.5, 5.5}, {false, false, false, true, false});
  rows_b[1].outcome = FlightOutcome::kLeftWorld;
  rows_b[3].outcome = FlightOutcome::kLeftWorld;
  const ComparisonReport report = ComparePaired(Pointers(rows_a), Pointers(rows_b), "a", "b", 1);
  ASSERT_EQ(report.metrics.size(), 1u);
  EXPECT_EQ(report.metrics[0].pairs, 3);
  EXPECT_DOUBLE_EQ(report.metrics[0].mean_difference, 0.5);
  ASSERT_EQ(report.failures.size(), 1u);
  EXPECT_EQ(report.failures[0].both_pass, 3);
  EXPECT_EQ(report.failures[0].candidate_only, 0);
}

}  // namespace
}  // namespace ridgeline::results
