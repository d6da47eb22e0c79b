#pragma once
/// @file
/// Overlapping Allan deviation of a rate signal and the fit of its white-noise
/// and random-walk coefficients (IEEE Std 952 / 1554 practice).

#include <vector>

namespace ridgeline::vehicle {

/// One point of an Allan deviation curve.
struct AllanPoint {
  double tau_s = 0.0;      ///< Cluster time tau = m tau_0 [s].
  double deviation = 0.0;  ///< Overlapping Allan deviation sigma(tau) [signal unit].
  double clusters = 0.0;   ///< Independent clusters behind the point, N / m [-].
};

/// Overlapping Allan deviation of `rate` (samples every `sample_period_s`) at
/// about `points_per_decade` logarithmically spaced cluster sizes m from 1 to
/// N / 10 (so every point averages at least ~10 independent clusters):
///   theta_k = tau_0 sum_{i<k} rate_i,
///   sigma^2(tau) = sum_k (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 tau^2 (N - 2m)).
std::vector<AllanPoint> OverlappingAllanDeviation(const std::vector<double>& rate, double sample_period_s,
                                                  int points_per_decade = 10);

/// Coefficients of sigma^2(tau) = N^2 / tau + K^2 tau / 3.
struct AllanFit {
  double noise_density = 0.0;     ///< N [unit sqrt(s)], i.e. unit/sqrt(Hz).
  double bias_random_walk = 0.0;  ///< K [unit / sqrt(s)].
};

/// Least-squares fit of N^2 and K^2 to the points with tau in [tau_min_s,
/// tau_max_s], each point weighted by clusters / sigma^4 (the inverse of the
/// Allan variance's sampling variance, about sigma^4 / clusters).
AllanFit FitWhiteNoiseAndRandomWalk(const std::vector<AllanPoint>& points, double tau_min_s, double tau_max_s);

}  // namespace ridgeline::vehicle
