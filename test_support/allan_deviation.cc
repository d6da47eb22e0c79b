#include "test_support/allan_deviation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ridgeline::vehicle {

std::vector<AllanPoint> OverlappingAllanDeviation(const std::vector<double>& rate, double sample_period_s,
                                                  int points_per_decade) {
  std::vector<AllanPoint> points;
  const std::size_t n = rate.size();
  if (n < 20) return points;
  std::vector<double> theta(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + rate[i] * sample_period_s;
  const std::size_t m_max = n / 10;
  std::size_t previous = 0;
  for (int j = 0;; ++j) {
    const auto m = static_cast<std::size_t>(std::llround(std::pow(10.0, static_cast<double>(j) / points_per_decade)));
    if (m > m_max) break;
    if (m == previous) continue;
    previous = m;
    const double tau = static_cast<double>(m) * sample_period_s;
    const std::size_t terms = n + 1 - 2 * m;
    double sum = 0.0;
    for (std::size_t k = 0; k < terms; ++k) {
      const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
      sum += d * d;
    }
    points.push_back({tau, std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(terms))),
                      static_cast<double>(n) / static_cast<double>(m)});
  }
  return points;
}

AllanFit FitWhiteNoiseAndRandomWalk(const std::vector<AllanPoint>& points, double tau_min_s, double tau_max_s) {
  // Minimise sum w_i (A / tau_i + B tau_i / 3 - s_i)^2, w_i = clusters_i / s_i^2, s = sigma^2.
  double saa = 0.0, sab = 0.0, sbb = 0.0, sa = 0.0, sb = 0.0;
  for (const AllanPoint& point : points) {
    if (point.tau_s < tau_min_s || point.tau_s > tau_max_s || point.deviation <= 0.0) continue;
    const double s = point.deviation * point.deviation;
    const double w = (point.clusters > 0.0 ? point.clusters : 1.0) / (s * s);
    const double a = 1.0 / point.tau_s;
    const double b = point.tau_s / 3.0;
    saa += w * a * a;
    sab += w * a * b;
    sbb += w * b * b;
    sa += w * a * s;
    sb += w * b * s;
  }
  const double det = saa * sbb - sab * sab;
  AllanFit fit;
  if (det == 0.0) return fit;
  const double white = (sa * sbb - sb * sab) / det;
  const double walk = (saa * sb - sab * sa) / det;
  fit.noise_density = std::sqrt(std::max(white, 0.0));
  fit.bias_random_walk = std::sqrt(std::max(walk, 0.0));
  return fit;
}

}  // namespace ridgeline::vehicle
