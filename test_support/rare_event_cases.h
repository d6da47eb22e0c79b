#pragma once
/// @file
/// Limit states in standard normal space with exact failure probabilities,
/// for the rare-event estimators' tests and benchmark. Failure iff g(z) <= 0.
/// The exact values are computed here from std::erfc and finite series, apart
/// from the estimators' own (Boost) normal quantile.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <span>
#include <string>

namespace ridgeline::test_support {

/// Phi(-beta), the standard normal upper tail.
inline double NormalUpperTail(double beta) { return 0.5 * std::erfc(beta / std::numbers::sqrt2); }

/// Q(d/2, x) = Gamma(d/2, x) / Gamma(d/2) = P(chi^2_d > 2x), by the finite
/// series of integer and half-integer order:
///   even d = 2m:     e^-x sum_{i<m} x^i / i!
///   odd  d = 2m + 1: erfc(sqrt x) + e^-x sum_{i<m} x^(i+1/2) / Gamma(i + 3/2).
inline double UpperRegularizedGammaHalfInteger(int d, double x) {
  double sum = 0.0;
  if (d % 2 == 0) {
    double term = 1.0;
    for (int i = 0; i < d / 2; ++i) {
      if (i > 0) term *= x / i;
      sum += term;
    }
    return std::exp(-x) * sum;
  }
  double term = std::sqrt(x) / (0.5 * std::sqrt(std::numbers::pi));  // x^(1/2) / Gamma(3/2)
  for (int i = 0; i < d / 2; ++i) {
    if (i > 0) term *= x / (i + 0.5);
    sum += term;
  }
  return std::erfc(std::sqrt(x)) + std::exp(-x) * sum;
}

/// The root of a decreasing `f` on [low, high] with f = target, by bisection.
inline double SolveDecreasing(const std::function<double(double)>& f, double target, double low, double high) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    if (f(mid) > target) {
      low = mid;
    } else {
      high = mid;
    }
  }
  return 0.5 * (low + high);
}

/// A limit state with its exact failure probability.
struct RareEventCase {
  std::string name;
  int dimension = 0;
  double exact = 0.0;  ///< P(g(Z) <= 0) [-].
  std::function<double(std::span<const double>)> margin;
};

/// g(z) = beta - a.z / |a|, a_k = k + 1: P_F = Phi(-beta).
inline RareEventCase LinearCase(int d, double probability) {
  const double beta = SolveDecreasing(NormalUpperTail, probability, 0.0, 40.0);
  double norm = 0.0;
  for (int k = 0; k < d; ++k) norm += (k + 1.0) * (k + 1.0);
  norm = std::sqrt(norm);
  return {"linear d=" + std::to_string(d), d, NormalUpperTail(beta), [beta, norm](std::span<const double> z) {
            double projection = 0.0;
            for (std::size_t k = 0; k < z.size(); ++k) projection += (static_cast<double>(k) + 1.0) * z[k];
            return beta - projection / norm;
          }};
}

/// g(z) = r - |z|: P_F = P(|Z|^2 >= r^2) = Q(d/2, r^2/2).
inline RareEventCase SphereCase(int d, double probability) {
  const auto tail = [d](double r) { return UpperRegularizedGammaHalfInteger(d, 0.5 * r * r); };
  const double r = SolveDecreasing(tail, probability, 0.0, 60.0);
  return {"sphere d=" + std::to_string(d), d, tail(r), [r](std::span<const double> z) {
            double squared = 0.0;
            for (const double value : z) squared += value * value;
            return r - std::sqrt(squared);
          }};
}

/// g(z) = beta - |z_1|, two opposite regions: P_F = 2 Phi(-beta).
inline RareEventCase TwoSidedCase(int d, double probability) {
  const double beta = SolveDecreasing(NormalUpperTail, 0.5 * probability, 0.0, 40.0);
  return {"two-sided d=" + std::to_string(d), d, 2.0 * NormalUpperTail(beta),
          [beta](std::span<const double> z) { return beta - std::abs(z[0]); }};
}

/// g(z) = beta - max_{i<k} z_i, k orthogonal half-spaces: P_F = 1 - (1 - Phi(-beta))^k.
inline RareEventCase HalfSpacesCase(int d, int k, double probability) {
  const auto union_tail = [k](double beta) { return -std::expm1(k * std::log1p(-NormalUpperTail(beta))); };
  const double beta = SolveDecreasing(union_tail, probability, 0.0, 40.0);
  return {"half-spaces k=" + std::to_string(k) + " d=" + std::to_string(d), d, union_tail(beta),
          [beta, k](std::span<const double> z) {
            double largest = z[0];
            for (int i = 1; i < k; ++i) largest = std::max(largest, z[static_cast<std::size_t>(i)]);
            return beta - largest;
          }};
}

}  // namespace ridgeline::test_support
