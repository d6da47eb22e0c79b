#include "results/sensitivity_indices.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/random_stream.h"
#include "results/statistics.h"

namespace ridgeline::results {
namespace {

struct SobolSums {
  double variance = 0.0;
  std::vector<double> first_order, total;
};

/// Point estimates on the rows `rows` (indices into the N rows, repeats allowed).
SobolSums Estimate(const std::vector<double>& f_a, const std::vector<double>& f_b,
                   const std::vector<std::vector<double>>& f_ab, const std::vector<std::size_t>& rows) {
  const auto n = static_cast<double>(rows.size());
  double mean = 0.0;
  for (const std::size_t r : rows) mean += f_a[r] + f_b[r];
  mean /= 2.0 * n;
  double squares = 0.0;
  for (const std::size_t r : rows) squares += (f_a[r] - mean) * (f_a[r] - mean) + (f_b[r] - mean) * (f_b[r] - mean);
  SobolSums sums;
  sums.variance = squares / (2.0 * n - 1.0);
  for (const std::vector<double>& column : f_ab) {
    double first = 0.0, total = 0.0;
    for (const std::size_t r : rows) {
      first += (f_b[r] - mean) * (column[r] - f_a[r]);
      total += (f_a[r] - column[r]) * (f_a[r] - column[r]);
    }
    sums.first_order.push_back(sums.variance > 0.0 ? first / n / sums.variance : std::nan(""));
    sums.total.push_back(sums.variance > 0.0 ? total / (2.0 * n) / sums.variance : std::nan(""));
  }
  return sums;
}

/// Percentile interval of `samples` (sorted here) around `value`; NaN samples are ignored.
IndexEstimate WithInterval(double value, std::vector<double> samples, double confidence) {
  IndexEstimate estimate{value, value, value};
  std::erase_if(samples, [](double x) { return !std::isfinite(x); });
  if (samples.empty()) return estimate;
  std::sort(samples.begin(), samples.end());
  estimate.low = SampleQuantile(samples, (1.0 - confidence) / 2.0);
  estimate.high = SampleQuantile(samples, (1.0 + confidence) / 2.0);
  return estimate;
}

std::vector<std::size_t> Resample(RandomStream& stream, std::size_t count) {
  if (count == 0) return {};
  std::vector<std::size_t> rows(count);
  for (std::size_t& row : rows) row = static_cast<std::size_t>(stream.NextU64() % count);
  return rows;
}

}  // namespace

SobolIndices EstimateSobolIndices(const std::vector<double>& f_a, const std::vector<double>& f_b,
                                  const std::vector<std::vector<double>>& f_ab, int bootstrap, std::uint64_t seed,
                                  double confidence) {
  const std::size_t n = f_a.size();
  if (n < 2 || f_b.size() != n) throw std::invalid_argument("Sobol indices need N >= 2 rows of A and of B");
  for (const std::vector<double>& column : f_ab) {
    if (column.size() != n) throw std::invalid_argument("Sobol indices: every A_B^i needs N rows");
  }
  std::vector<std::size_t> all(n);
  for (std::size_t r = 0; r < n; ++r) all[r] = r;
  const SobolSums point = Estimate(f_a, f_b, f_ab, all);
  if (!(point.variance > 0.0)) throw std::invalid_argument("Sobol indices: the output is constant (variance 0)");
  const std::size_t d = f_ab.size();
  std::vector<std::vector<double>> first_samples(d), total_samples(d);
  for (int b = 0; b < bootstrap; ++b) {
    RandomStream stream(seed, static_cast<std::uint64_t>(b), "sensitivity.bootstrap");
    const SobolSums sums = Estimate(f_a, f_b, f_ab, Resample(stream, n));
    for (std::size_t i = 0; i < d; ++i) {
      first_samples[i].push_back(sums.first_order[i]);
      total_samples[i].push_back(sums.total[i]);
    }
  }
  SobolIndices indices;
  indices.variance = point.variance;
  for (std::size_t i = 0; i < d; ++i) {
    indices.first_order.push_back(WithInterval(point.first_order[i], first_samples[i], confidence));
    indices.total.push_back(WithInterval(point.total[i], total_samples[i], confidence));
  }
  return indices;
}

std::vector<ElementaryEffectStatistics> MorrisStatistics(const std::vector<std::vector<double>>& effects, int bootstrap,
                                                         std::uint64_t seed, double confidence) {
  if (effects.empty() || effects[0].empty()) throw std::invalid_argument("Morris statistics need effects");
  const std::size_t r = effects[0].size();
  for (const std::vector<double>& factor : effects) {
    if (factor.size() != r) throw std::invalid_argument("Morris statistics: one effect per factor and trajectory");
  }
  auto mean_absolute = [](const std::vector<double>& values, const std::vector<std::size_t>& rows) {
    double sum = 0.0;
    for (const std::size_t t : rows) sum += std::fabs(values[t]);
    return sum / static_cast<double>(rows.size());
  };
  std::vector<std::size_t> all(r);
  for (std::size_t t = 0; t < r; ++t) all[t] = t;
  std::vector<std::vector<double>> samples(effects.size());
  for (int b = 0; b < bootstrap; ++b) {
    RandomStream stream(seed, static_cast<std::uint64_t>(b), "sensitivity.morris_bootstrap");
    const std::vector<std::size_t> rows = Resample(stream, r);
    for (std::size_t i = 0; i < effects.size(); ++i) samples[i].push_back(mean_absolute(effects[i], rows));
  }
  std::vector<ElementaryEffectStatistics> statistics;
  for (std::size_t i = 0; i < effects.size(); ++i) {
    ElementaryEffectStatistics factor;
    double sum = 0.0;
    for (const double effect : effects[i]) sum += effect;
    factor.mu = sum / static_cast<double>(r);
    double squares = 0.0;
    for (const double effect : effects[i]) squares += (effect - factor.mu) * (effect - factor.mu);
    factor.sigma = r > 1 ? std::sqrt(squares / static_cast<double>(r - 1)) : 0.0;
    factor.mu_star = WithInterval(mean_absolute(effects[i], all), samples[i], confidence);
    statistics.push_back(factor);
  }
  return statistics;
}

}  // namespace ridgeline::results
