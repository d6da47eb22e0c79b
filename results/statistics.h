#pragma once
/// @file
/// Distribution-free statistics for Monte-Carlo campaigns (docs/statistics.md):
/// sample moments, quantiles with order-statistic confidence intervals,
/// Clopper-Pearson bounds on failure rates, Wilks flight counts and seeded
/// percentile-bootstrap intervals. Everything here works on plain vectors of
/// values; nothing knows about files.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ridgeline::results {

/// A closed interval; -inf / +inf when the data cannot bound that side.
struct Interval {
  double lower = 0.0;
  double upper = 0.0;
};

/// Regularised incomplete beta inverse: x with I_x(a, b) = probability
/// (Boost.Math ibeta_inv). a, b > 0; probability in [0, 1].
double IncompleteBetaInverse(double a, double b, double probability);

/// P(K <= k) for K ~ Binomial(n, p); 0 for k < 0, 1 for k >= n.
double BinomialCdf(long k, long n, double p);

/// Clopper-Pearson one-sided upper bound on a failure probability after
/// `failures` in `trials`: p_U = BetaInv(confidence; k + 1, n - k), 1 when
/// k == n; with k = 0 it equals 1 - (1 - confidence)^(1/n).
/// @throws std::invalid_argument unless 0 <= failures <= trials, trials >= 1,
///         0 < confidence < 1.
double ClopperPearsonUpper(long failures, long trials, double confidence);
/// One-sided lower bound: p_L = BetaInv(1 - confidence; k, n - k + 1), 0 when k == 0.
double ClopperPearsonLower(long failures, long trials, double confidence);

/// Smallest n for which the `order`-th largest of n flights (order 1 = the
/// worst) bounds the `gamma`-quantile from above with confidence `beta`
/// (Wilks): 1 - sum_{j=n-r+1..n} C(n,j) gamma^j (1-gamma)^(n-j) >= beta.
/// @throws std::invalid_argument unless 0 < gamma, beta < 1 and order >= 1.
long WilksFlightsNeeded(double gamma, double beta, int order = 1);

/// Sample quantile, Hyndman-Fan type 7 (linear between order statistics, as
/// numpy's default) of `sorted` (ascending, non-empty), p in [0, 1].
double SampleQuantile(const std::vector<double>& sorted, double p);

/// 1-based order-statistic indices. P(X_(lower) <= q_p <= X_(upper)) >=
/// confidence for any continuous distribution; lower = 0 means unbounded
/// below, upper = n + 1 unbounded above. Each tail gets (1 - confidence) / 2.
struct OrderStatisticIndices {
  long lower = 0;
  long upper = 0;
};
OrderStatisticIndices QuantileConfidenceIndices(long n, double p, double confidence);
/// One-sided: smallest index u with P(q_p <= X_(u)) >= confidence (n + 1 if none).
long QuantileUpperBoundIndex(long n, double p, double confidence);
/// One-sided: largest index l with P(X_(l) <= q_p) >= confidence (0 if none).
long QuantileLowerBoundIndex(long n, double p, double confidence);

/// Two-sided distribution-free interval for the p-quantile of `sorted`.
Interval QuantileConfidenceInterval(const std::vector<double>& sorted, double p, double confidence);
/// Value of 1-based order statistic `index` (-inf for 0, +inf for n + 1).
double OrderStatistic(const std::vector<double>& sorted, long index);

/// Percentile bootstrap interval (two-sided, equal tails) of `statistic` over
/// `resamples` resamples drawn with replacement from `values`, from the
/// seeded stream (campaign_seed, 0, stream_name). Deterministic.
Interval BootstrapInterval(const std::vector<double>& values,
                           const std::function<double(const std::vector<double>&)>& statistic, double confidence,
                           int resamples, std::uint64_t seed, const std::string& stream_name);

double Mean(const std::vector<double>& values);
/// Sample standard deviation (n - 1 denominator); 0 for fewer than 2 values.
double StandardDeviation(const std::vector<double>& values);
/// Median (type 7) of unsorted values.
double Median(std::vector<double> values);

/// One quantile of a metric with its two-sided confidence interval.
struct QuantileSummary {
  double p = 0.0;      ///< Probability level, e.g. 0.95.
  double value = 0.0;  ///< Type-7 sample quantile.
  Interval interval;   ///< Order-statistic interval at the summary's confidence.
};

/// Count, moments and quantiles of one metric of one variant.
struct MetricSummary {
  std::string metric;
  long count = 0;  ///< Values that are not NaN (+inf, e.g. never settled, counts and sorts last).
  double mean = 0.0;
  double standard_deviation = 0.0;
  double min = 0.0;
  double max = 0.0;
  double confidence = 0.95;
  std::vector<QuantileSummary> quantiles;  ///< p1, p5, p50, p95, p99.
};

/// Levels reported for every metric.
inline const std::vector<double> kReportedQuantiles = {0.01, 0.05, 0.50, 0.95, 0.99};

MetricSummary SummariseMetric(const std::string& metric, const std::vector<double>& values, double confidence);

/// A failure rate with its one-sided Clopper-Pearson bounds.
struct RateSummary {
  std::string name;
  long failures = 0;
  long trials = 0;
  double rate = 0.0;         ///< failures / trials.
  double upper_bound = 1.0;  ///< One-sided upper bound at `confidence`.
  double lower_bound = 0.0;  ///< One-sided lower bound at `confidence`.
  double confidence = 0.95;
};
RateSummary SummariseRate(const std::string& name, long failures, long trials, double confidence);

/// Wilks check of a campaign: can its worst flight bound the gamma-quantile at beta?
struct WilksSummary {
  double gamma = 0.0;
  double beta = 0.0;
  long flights_needed_worst = 0;   ///< Order 1.
  long flights_needed_second = 0;  ///< Order 2.
  long flights_needed_third = 0;   ///< Order 3.
  long flights_available = 0;
  bool enough = false;  ///< flights_available >= flights_needed_worst.
};
WilksSummary SummariseWilks(double gamma, double beta, long flights_available);

}  // namespace ridgeline::results
