#include "results/statistics.h"

#include <algorithm>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/random_stream.h"

namespace ridgeline::results {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void RequireProbability(double value, const char* what) {
  if (!(value > 0.0 && value < 1.0)) {
    throw std::invalid_argument(std::string(what) + " must be in (0, 1), got " + std::to_string(value));
  }
}

void RequireCounts(long failures, long trials) {
  if (trials < 1 || failures < 0 || failures > trials) {
    throw std::invalid_argument("need 0 <= failures <= trials and trials >= 1, got " + std::to_string(failures) +
                                " of " + std::to_string(trials));
  }
}

}  // namespace

double IncompleteBetaInverse(double a, double b, double probability) {
  return boost::math::ibeta_inv(a, b, probability);
}

double BinomialCdf(long k, long n, double p) {
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  // P(K <= k) = I_{1-p}(n - k, k + 1).
  return boost::math::ibeta(static_cast<double>(n - k), static_cast<double>(k + 1), 1.0 - p);
}

double ClopperPearsonUpper(long failures, long trials, double confidence) {
  RequireCounts(failures, trials);
  RequireProbability(confidence, "confidence");
  if (failures == trials) return 1.0;
  return IncompleteBetaInverse(static_cast<double>(failures + 1), static_cast<double>(trials - failures), confidence);
}

double ClopperPearsonLower(long failures, long trials, double confidence) {
  RequireCounts(failures, trials);
  RequireProbability(confidence, "confidence");
  if (failures == 0) return 0.0;
  return IncompleteBetaInverse(static_cast<double>(failures), static_cast<double>(trials - failures + 1),
                               1.0 - confidence);
}

long WilksFlightsNeeded(double gamma, double beta, int order) {
  RequireProbability(gamma, "gamma");
  RequireProbability(beta, "beta");
  if (order < 1) throw std::invalid_argument("order must be >= 1");
  // The order-th largest X_(n-r+1) bounds q_gamma when P(K <= n - r) >= beta,
  // K ~ Binomial(n, gamma) the number of flights below q_gamma.
  for (long n = order;; ++n) {
    if (BinomialCdf(n - order, n, gamma) >= beta) return n;
    if (n > 100'000'000) throw std::invalid_argument("Wilks count beyond 1e8 flights");
  }
}

double SampleQuantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantile of no values");
  const double h = static_cast<double>(sorted.size() - 1) * std::clamp(p, 0.0, 1.0);
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = h - static_cast<double>(below);
  // Guards keep +inf values (never settled) from producing 0 * inf = NaN.
  if (fraction == 0.0 || sorted[above] == sorted[below]) return sorted[below];
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

long QuantileUpperBoundIndex(long n, double p, double confidence) {
  // P(q_p <= X_(u)) = P(fewer than u of n below q_p) = F(u - 1).
  for (long u = 1; u <= n; ++u) {
    if (BinomialCdf(u - 1, n, p) >= confidence) return u;
  }
  return n + 1;
}

long QuantileLowerBoundIndex(long n, double p, double confidence) {
  // P(X_(l) <= q_p) = P(at least l of n below q_p) = 1 - F(l - 1).
  for (long l = n; l >= 1; --l) {
    if (1.0 - BinomialCdf(l - 1, n, p) >= confidence) return l;
  }
  return 0;
}

OrderStatisticIndices QuantileConfidenceIndices(long n, double p, double confidence) {
  RequireProbability(confidence, "confidence");
  const double one_sided = 1.0 - (1.0 - confidence) / 2.0;
  return {QuantileLowerBoundIndex(n, p, one_sided), QuantileUpperBoundIndex(n, p, one_sided)};
}

double OrderStatistic(const std::vector<double>& sorted, long index) {
  if (index <= 0) return -kInfinity;
  if (index > static_cast<long>(sorted.size())) return kInfinity;
  return sorted[static_cast<std::size_t>(index - 1)];
}

Interval QuantileConfidenceInterval(const std::vector<double>& sorted, double p, double confidence) {
  const OrderStatisticIndices indices = QuantileConfidenceIndices(static_cast<long>(sorted.size()), p, confidence);
  return {OrderStatistic(sorted, indices.lower), OrderStatistic(sorted, indices.upper)};
}

Interval BootstrapInterval(const std::vector<double>& values,
                           const std::function<double(const std::vector<double>&)>& statistic, double confidence,
                           int resamples, std::uint64_t seed, const std::string& stream_name) {
  RequireProbability(confidence, "confidence");
  if (values.empty() || resamples < 1) throw std::invalid_argument("bootstrap needs values and resamples");
  RandomStream stream(seed, 0, stream_name);
  std::vector<double> resample(values.size());
  std::vector<double> statistics;
  statistics.reserve(static_cast<std::size_t>(resamples));
  const double n = static_cast<double>(values.size());
  for (int r = 0; r < resamples; ++r) {
    for (double& value : resample) {
      const auto index = std::min(values.size() - 1, static_cast<std::size_t>(stream.Uniform() * n));
      value = values[index];
    }
    statistics.push_back(statistic(resample));
  }
  std::sort(statistics.begin(), statistics.end());
  const double tail = (1.0 - confidence) / 2.0;
  return {SampleQuantile(statistics, tail), SampleQuantile(statistics, 1.0 - tail)};
}

double Mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double StandardDeviation(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double mean = Mean(values);
  double sum = 0.0;
  for (double value : values) sum += (value - mean) * (value - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return SampleQuantile(values, 0.5);
}

MetricSummary SummariseMetric(const std::string& metric, const std::vector<double>& values, double confidence) {
  MetricSummary summary;
  summary.metric = metric;
  summary.confidence = confidence;
  std::vector<double> sorted;
  for (double value : values) {
    if (!std::isnan(value)) sorted.push_back(value);
  }
  std::sort(sorted.begin(), sorted.end());
  summary.count = static_cast<long>(sorted.size());
  if (sorted.empty()) return summary;
  summary.mean = Mean(sorted);
  summary.standard_deviation = StandardDeviation(sorted);
  summary.min = sorted.front();
  summary.max = sorted.back();
  for (double p : kReportedQuantiles) {
    summary.quantiles.push_back({p, SampleQuantile(sorted, p), QuantileConfidenceInterval(sorted, p, confidence)});
  }
  return summary;
}

RateSummary SummariseRate(const std::string& name, long failures, long trials, double confidence) {
  RateSummary summary;
  summary.name = name;
  summary.failures = failures;
  summary.trials = trials;
  summary.confidence = confidence;
  if (trials == 0) return summary;
  summary.rate = static_cast<double>(failures) / static_cast<double>(trials);
  summary.upper_bound = ClopperPearsonUpper(failures, trials, confidence);
  summary.lower_bound = ClopperPearsonLower(failures, trials, confidence);
  return summary;
}

WilksSummary SummariseWilks(double gamma, double beta, long flights_available) {
  WilksSummary summary;
  summary.gamma = gamma;
  summary.beta = beta;
  summary.flights_needed_worst = WilksFlightsNeeded(gamma, beta, 1);
  summary.flights_needed_second = WilksFlightsNeeded(gamma, beta, 2);
  summary.flights_needed_third = WilksFlightsNeeded(gamma, beta, 3);
  summary.flights_available = flights_available;
  summary.enough = flights_available >= summary.flights_needed_worst;
  return summary;
}

}  // namespace ridgeline::results
