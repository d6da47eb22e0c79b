#pragma once
/// @file
/// Rational transfer functions for the linear analysis of the height loops:
/// closed-loop assembly, poles, exact (zero-order-hold) step responses and
/// step-response metrics. Analysis code only: allocates, never called from
/// the flight loop.

#include <complex>
#include <vector>

namespace ridgeline::gnc {

/// Polynomial in s, coefficients in ascending powers: c[0] + c[1] s + ...
using Polynomial = std::vector<double>;

Polynomial Add(const Polynomial& a, const Polynomial& b);
Polynomial Multiply(const Polynomial& a, const Polynomial& b);
Polynomial Scale(const Polynomial& a, double factor);
/// Value at s = 0.
inline double ValueAtZero(const Polynomial& p) { return p.empty() ? 0.0 : p[0]; }
/// Roots (companion-matrix eigenvalues) of `p`; trailing zero coefficients ignored.
std::vector<std::complex<double>> Roots(const Polynomial& p);

/// G(s) = numerator(s) / denominator(s).
struct TransferFunction {
  Polynomial numerator{0.0};
  Polynomial denominator{1.0};

  /// G(j omega).
  std::complex<double> FrequencyResponse(double omega_rad_s) const;
  /// G(0) (infinite for a pole at the origin).
  double DcGain() const;
  std::vector<std::complex<double>> Poles() const { return Roots(denominator); }
  std::vector<std::complex<double>> Zeros() const { return Roots(numerator); }
};

/// Closed loop y/r of the two-degree-of-freedom loop
///   u = C(s) (r - y) - D(s) y,   y = G(s) u,
/// i.e. T = G C / (1 + G (C + D)), assembled without spurious common factors:
///   T = gn cn dd / (gd cd dd + gn (cn dd + dn cd)).
/// D = 0 (numerator {0}) gives the classical unity-feedback loop.
TransferFunction CloseLoop(const TransferFunction& plant, const TransferFunction& forward,
                           const TransferFunction& feedback);

/// Samples of a unit-step response.
struct StepResponse {
  double time_step_s = 0.0;    ///< Sample spacing [s]; sample k is at t = k dt.
  std::vector<double> output;  ///< y(k dt) for a unit step applied at t = 0.
  double final_value = 0.0;    ///< Analytic steady state G(0) (NaN when unstable).
  bool stable = false;         ///< All poles strictly in the left half plane.
};

/// Exact step response at the sample instants (zero-order-hold
/// discretisation of the controllable canonical realisation, matrix
/// exponential of the augmented [A B; 0 0]). `time_step_s` 0 picks
/// min(1 ms, 0.02 / fastest pole); `duration_s` 0 picks 12 / slowest pole's
/// decay rate, between 5 s and 400 s. Requires a proper G.
/// @throws std::invalid_argument for an improper G or a zero denominator.
StepResponse ComputeStepResponse(const TransferFunction& system, double duration_s = 0.0, double time_step_s = 0.0);

/// Step-response metrics (MATLAB stepinfo conventions unless noted). All
/// relative to the final value y_f; times in seconds; NaN when undefined.
struct StepResponseMetrics {
  double final_value = 0.0;                ///< y_f.
  double overshoot_percent = 0.0;          ///< 100 (max y - y_f) / y_f, 0 if never above.
  double peak_time_s = 0.0;                ///< Time of max y (NaN without overshoot).
  double rise_time_10_90_s = 0.0;          ///< First 10% crossing to first 90% crossing.
  double rise_time_0_100_s = 0.0;          ///< First time y reaches y_f (NaN if never).
  double settling_time_2_percent_s = 0.0;  ///< After this |y - y_f| <= 2% y_f.
  double settling_time_5_percent_s = 0.0;  ///< After this |y - y_f| <= 5% y_f.
  /// Ratio of the second to the first overshoot above y_f (the attenuation
  /// method's decay ratio; 0 when there is no second peak above y_f).
  double decay_ratio = 0.0;
  double first_peak_time_s = 0.0;     ///< Time of the first local maximum above y_f.
  double oscillation_period_s = 0.0;  ///< Time between the first two such maxima.
};

/// Metrics of `response` (crossing times interpolated linearly between samples).
StepResponseMetrics ComputeStepMetrics(const StepResponse& response);

}  // namespace ridgeline::gnc
