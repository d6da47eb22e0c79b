#include "results/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "core/random_stream.h"

namespace ridgeline::results {
namespace {

/// Independent check: P(K <= k), K ~ Binomial(n, p), summed term by term in logs.
double DirectBinomialCdf(long k, long n, double p) {
  double sum = 0.0;
  for (long j = 0; j <= k; ++j) {
    const double log_term = std::lgamma(static_cast<double>(n + 1)) - std::lgamma(static_cast<double>(j + 1)) -
                            std::lgamma(static_cast<double>(n - j + 1)) + static_cast<double>(j) * std::log(p) +
                            static_cast<double>(n - j) * std::log1p(-p);
    sum += std::exp(log_term);
  }
  return sum;
}

TEST(StatisticsTest, BinomialCdfMatchesDirectSum) {
  for (long n : {1L, 7L, 59L, 300L}) {
    for (double p : {0.01, 0.3, 0.95}) {
      for (long k = 0; k < n; k += std::max(1L, n / 7)) {
        EXPECT_NEAR(BinomialCdf(k, n, p), DirectBinomialCdf(k, n, p), 1e-10) << n << " " << p << " " << k;
      }
    }
  }
}

TEST(StatisticsTest, ClopperPearsonMatchesPublishedValues) {
  // Zero failures: p_U = 1 - alpha^(1/n) (Clopper-Pearson with k = 0); 59 flights at 95% -> 4.95%.
  EXPECT_NEAR(ClopperPearsonUpper(0, 59, 0.95), 1.0 - std::pow(0.05, 1.0 / 59.0), 1e-12);
  EXPECT_NEAR(ClopperPearsonUpper(0, 59, 0.95), 0.0495, 1e-4);
  // "Rule of three": 0 of 300 at 95% -> about 3/300.
  EXPECT_NEAR(ClopperPearsonUpper(0, 300, 0.95), 0.00994, 1e-5);
  // Published two-sided 95% Clopper-Pearson interval for 5 of 10: (0.1871, 0.8129).
  EXPECT_NEAR(ClopperPearsonLower(5, 10, 0.975), 0.1871, 1e-4);
  EXPECT_NEAR(ClopperPearsonUpper(5, 10, 0.975), 0.8129, 1e-4);
  // Published two-sided 95% interval for 0 of 10: (0, 0.3085); 1 of 10: (0.0025, 0.4450).
  EXPECT_NEAR(ClopperPearsonUpper(0, 10, 0.975), 0.3085, 1e-4);
  EXPECT_NEAR(ClopperPearsonLower(1, 10, 0.975), 0.0025, 1e-4);
  EXPECT_NEAR(ClopperPearsonUpper(1, 10, 0.975), 0.4450, 1e-4);
  EXPECT_EQ(ClopperPearsonUpper(10, 10, 0.95), 1.0);
  EXPECT_EQ(ClopperPearsonLower(0, 10, 0.95), 0.0);
  // Definition: at the bound, P(K <= k) = 1 - confidence.
  const double upper = ClopperPearsonUpper(3, 40, 0.95);
  EXPECT_NEAR(DirectBinomialCdf(3, 40, upper), 0.05, 1e-9);
  EXPECT_THROW(ClopperPearsonUpper(5, 4, 0.95), std::invalid_argument);
  EXPECT_THROW(ClopperPearsonUpper(0, 4, 1.0), std::invalid_argument);
}

TEST(StatisticsTest, WilksCountsMatchPublishedTable) {
  struct Row {
    double gamma, beta;
    long worst, second, third;
  };
  // Wilks (1941) sample sizes, worst / 2nd worst / 3rd worst, as tabulated for release gates.
  const Row rows[] = {{0.95, 0.95, 59, 93, 124},
                      {0.99, 0.95, 299, 473, 628},
                      {0.9973, 0.90, 852, 1440, 1970},
                      {0.9973, 0.95, 1109, 1756, 2330}};
  for (const Row& row : rows) {
    EXPECT_EQ(WilksFlightsNeeded(row.gamma, row.beta, 1), row.worst) << row.gamma << "/" << row.beta;
    EXPECT_EQ(WilksFlightsNeeded(row.gamma, row.beta, 2), row.second) << row.gamma << "/" << row.beta;
    EXPECT_EQ(WilksFlightsNeeded(row.gamma, row.beta, 3), row.third) << row.gamma << "/" << row.beta;
  }
  const WilksSummary summary = SummariseWilks(0.95, 0.95, 58);
  EXPECT_EQ(summary.flights_needed_worst, 59);
  EXPECT_FALSE(summary.enough);
  EXPECT_TRUE(SummariseWilks(0.95, 0.95, 59).enough);
  // Wilks is the one-sided order-statistic bound for the quantile at the top.
  EXPECT_EQ(QuantileUpperBoundIndex(59, 0.95, 0.95), 59);
  EXPECT_EQ(QuantileUpperBoundIndex(58, 0.95, 0.95), 59);  // n + 1: unbounded
}

TEST(StatisticsTest, MedianIntervalsMatchPublishedOrderStatisticTable) {
  // Published distribution-free 95% intervals for the median: n = 10 -> (X(2), X(9)),
  // n = 20 -> (X(6), X(15)), n = 50 -> (X(18), X(33)).
  EXPECT_EQ(QuantileConfidenceIndices(10, 0.5, 0.95).lower, 2);
  EXPECT_EQ(QuantileConfidenceIndices(10, 0.5, 0.95).upper, 9);
  EXPECT_EQ(QuantileConfidenceIndices(20, 0.5, 0.95).lower, 6);
  EXPECT_EQ(QuantileConfidenceIndices(20, 0.5, 0.95).upper, 15);
  EXPECT_EQ(QuantileConfidenceIndices(50, 0.5, 0.95).lower, 18);
  EXPECT_EQ(QuantileConfidenceIndices(50, 0.5, 0.95).upper, 33);
  const std::vector<double> ten = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(QuantileConfidenceInterval(ten, 0.5, 0.95).lower, 2.0);
  EXPECT_EQ(QuantileConfidenceInterval(ten, 0.5, 0.95).upper, 9.0);
  EXPECT_TRUE(std::isinf(QuantileConfidenceInterval(ten, 0.99, 0.95).upper));  // too few flights
}

TEST(StatisticsTest, SampleQuantileIsTypeSeven) {
  const std::vector<double> sorted = {1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(SampleQuantile(sorted, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(SampleQuantile(sorted, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(SampleQuantile(sorted, 0.9), 3.7);  // numpy.quantile gives 3.7
  EXPECT_DOUBLE_EQ(SampleQuantile(sorted, 1.0), 4.0);
  EXPECT_NEAR(StandardDeviation(sorted), std::sqrt(5.0 / 3.0), 1e-12);
}

/// Tolerance on coverage: 2000 (resp. 1000) seeded trials give a binomial
/// standard error below 0.007 (resp. 0.01); we allow 0.03.
constexpr double kCoverageTolerance = 0.03;

TEST(StatisticsTest, QuantileIntervalsReachNominalCoverageOnSyntheticData) {
  // Given 2000 seeded samples of 200 standard normals, when the 90% intervals of the
  // median and the 95th percentile are computed, then they cover the true quantile at
  // least as often as promised (order-statistic intervals are conservative by at most
  // the exact discrete excess).
  struct Case {
    double p, true_quantile;
  };
  const Case cases[] = {{0.5, 0.0}, {0.95, 1.6448536269514722}};
  const long n = 200;
  const int trials = 2000;
  for (const Case& c : cases) {
    const OrderStatisticIndices indices = QuantileConfidenceIndices(n, c.p, 0.90);
    const double exact = BinomialCdf(indices.upper - 1, n, c.p) - BinomialCdf(indices.lower - 1, n, c.p);
    ASSERT_GE(exact, 0.90);
    int covered = 0;
    for (int trial = 0; trial < trials; ++trial) {
      RandomStream stream(7, static_cast<std::uint64_t>(trial), "test.quantile");
      std::vector<double> sample(static_cast<std::size_t>(n));
      for (double& value : sample) value = stream.Normal();
      std::sort(sample.begin(), sample.end());
      // Same as QuantileConfidenceInterval(sample, c.p, 0.90), indices computed once.
      if (OrderStatistic(sample, indices.lower) <= c.true_quantile &&
          c.true_quantile <= OrderStatistic(sample, indices.upper)) {
        ++covered;
      }
    }
    const double coverage = covered / static_cast<double>(trials);
    std::cout << "quantile p=" << c.p << " 90% interval: coverage " << coverage << " (exact " << exact << ")\n";
    EXPECT_GE(coverage, 0.90 - kCoverageTolerance) << "p = " << c.p;
    EXPECT_NEAR(coverage, exact, kCoverageTolerance) << "p = " << c.p;
  }
}

TEST(StatisticsTest, BootstrapIntervalReachesNominalCoverageOnSyntheticData) {
  // Given 1000 seeded samples of 60 normals N(1, 1), when the 90% percentile
  // bootstrap interval of the mean is computed from 400 resamples, then it covers 1
  // in 90% +- 3% of the samples. (The percentile bootstrap under-covers skewed data
  // at this size: 60 exponentials gave 0.872 with these seeds.)
  const int trials = 1000;
  int covered = 0;
  for (int trial = 0; trial < trials; ++trial) {
    RandomStream stream(11, static_cast<std::uint64_t>(trial), "test.bootstrap");
    std::vector<double> sample(60);
    for (double& value : sample) value = stream.Normal(1.0, 1.0);
    const Interval interval =
        BootstrapInterval(sample, Mean, 0.90, 400, static_cast<std::uint64_t>(trial), "bootstrap");
    if (interval.lower <= 1.0 && 1.0 <= interval.upper) ++covered;
  }
  std::cout << "bootstrap 90% interval of the mean: coverage " << covered / static_cast<double>(trials) << "\n";
  EXPECT_NEAR(covered / static_cast<double>(trials), 0.90, kCoverageTolerance);
}

TEST(StatisticsTest, BootstrapIsDeterministicForASeed) {
  const std::vector<double> values = {1.0, 4.0, 2.0, 8.0, 5.0, 7.0};
  const Interval a = BootstrapInterval(values, Mean, 0.9, 200, 3, "x");
  const Interval b = BootstrapInterval(values, Mean, 0.9, 200, 3, "x");
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_LT(a.lower, Mean(values));
  EXPECT_GT(a.upper, Mean(values));
}

TEST(StatisticsTest, SummariesLeaveOutNaNAndBoundRates) {
  const MetricSummary summary = SummariseMetric("x", {3.0, 1.0, std::numeric_limits<double>::quiet_NaN(), 2.0}, 0.95);
  EXPECT_EQ(summary.count, 3);
  EXPECT_DOUBLE_EQ(summary.mean, 2.0);
  EXPECT_DOUBLE_EQ(summary.min, 1.0);
  ASSERT_EQ(summary.quantiles.size(), 5u);
  EXPECT_DOUBLE_EQ(summary.quantiles[2].value, 2.0);
  // +inf (an event that never settled) is a value: it sorts last.
  const MetricSummary never = SummariseMetric("y", {1.0, std::numeric_limits<double>::infinity()}, 0.95);
  EXPECT_EQ(never.count, 2);
  EXPECT_TRUE(std::isinf(never.max));
  const RateSummary rate = SummariseRate("crash", 0, 59, 0.95);
  EXPECT_NEAR(rate.upper_bound, 0.0495, 1e-4);
  EXPECT_EQ(rate.rate, 0.0);
}

}  // namespace
}  // namespace ridgeline::results
