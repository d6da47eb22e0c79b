#include "gnc/transfer_function.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ridgeline::gnc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Polynomial Trimmed(const Polynomial& p) {
  Polynomial out = p;
  while (out.size() > 1 && out.back() == 0.0) out.pop_back();
  if (out.empty()) out.push_back(0.0);
  return out;
}

std::complex<double> Evaluate(const Polynomial& p, std::complex<double> s) {
  std::complex<double> value = 0.0;
  for (auto it = p.rbegin(); it != p.rend(); ++it) value = value * s + *it;
  return value;
}

/// exp(M) by scaling and squaring with a 20-term Taylor series (small M only).
Eigen::MatrixXd MatrixExponential(const Eigen::MatrixXd& m) {
  const double norm = m.lpNorm<Eigen::Infinity>();
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const Eigen::MatrixXd scaled = m / std::pow(2.0, squarings);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(m.rows(), m.cols());
  Eigen::MatrixXd sum = term;
  for (int k = 1; k <= 20; ++k) {
    term = term * scaled / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

/// Linear interpolation of the first time after sample `from` where y crosses `level` upwards.
double FirstCrossing(const std::vector<double>& y, double dt, double level) {
  for (std::size_t k = 1; k < y.size(); ++k) {
    if (y[k] >= level && y[k - 1] < level) {
      const double fraction = (level - y[k - 1]) / (y[k] - y[k - 1]);
      return (static_cast<double>(k - 1) + fraction) * dt;
    }
  }
  return (!y.empty() && y[0] >= level) ? 0.0 : kNaN;
}

double SettlingTime(const std::vector<double>& y, double dt, double final_value, double band) {
  const double limit = band * std::abs(final_value);
  for (std::size_t k = y.size(); k-- > 0;) {
    if (std::abs(y[k] - final_value) > limit) {
      if (k + 1 >= y.size()) return kNaN;  // not settled within the horizon
      // Interpolate the last exit from the band between samples k and k+1.
      const double e0 = std::abs(y[k] - final_value), e1 = std::abs(y[k + 1] - final_value);
      const double fraction = (e0 - limit) / std::max(e0 - e1, 1e-300);
      return (static_cast<double>(k) + std::clamp(fraction, 0.0, 1.0)) * dt;
    }
  }
  return 0.0;
}

}  // namespace

Polynomial Add(const Polynomial& a, const Polynomial& b) {
  Polynomial out(std::max(a.size(), b.size()), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) out[i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) out[i] += b[i];
  return Trimmed(out);
}

Polynomial Multiply(const Polynomial& a, const Polynomial& b) {
  if (a.empty() || b.empty()) return {0.0};
  Polynomial out(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return Trimmed(out);
}

Polynomial Scale(const Polynomial& a, double factor) {
  Polynomial out = a;
  for (double& c : out) c *= factor;
  return Trimmed(out);
}

std::vector<std::complex<double>> Roots(const Polynomial& p) {
  const Polynomial q = Trimmed(p);
  const auto degree = static_cast<Eigen::Index>(q.size()) - 1;
  if (degree < 1) return {};
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
  for (Eigen::Index i = 1; i < degree; ++i) companion(i, i - 1) = 1.0;
  for (Eigen::Index i = 0; i < degree; ++i) {
    companion(i, degree - 1) = -q[static_cast<std::size_t>(i)] / q.back();
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  std::vector<std::complex<double>> roots;
  for (Eigen::Index i = 0; i < degree; ++i) roots.push_back(solver.eigenvalues()(i));
  std::sort(roots.begin(), roots.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return roots;
}

std::complex<double> TransferFunction::FrequencyResponse(double omega_rad_s) const {
  const std::complex<double> s(0.0, omega_rad_s);
  return Evaluate(numerator, s) / Evaluate(denominator, s);
}

double TransferFunction::DcGain() const {
  const double den = ValueAtZero(denominator);
  if (den == 0.0) return std::numeric_limits<double>::infinity();
  return ValueAtZero(numerator) / den;
}

TransferFunction CloseLoop(const TransferFunction& plant, const TransferFunction& forward,
                           const TransferFunction& feedback) {
  const Polynomial& gn = plant.numerator;
  const Polynomial& gd = plant.denominator;
  const Polynomial& cn = forward.numerator;
  const Polynomial& cd = forward.denominator;
  const Polynomial& dn = feedback.numerator;
  const Polynomial& dd = feedback.denominator;
  TransferFunction closed;
  closed.numerator = Multiply(Multiply(gn, cn), dd);
  closed.denominator = Add(Multiply(Multiply(gd, cd), dd), Multiply(gn, Add(Multiply(cn, dd), Multiply(dn, cd))));
  return closed;
}

StepResponse ComputeStepResponse(const TransferFunction& system, double duration_s, double time_step_s) {
  const Polynomial den = Trimmed(system.denominator);
  Polynomial num = Trimmed(system.numerator);
  const std::size_t order = den.size() - 1;
  if (den.back() == 0.0) throw std::invalid_argument("transfer function with zero denominator");
  if (num.size() > den.size()) throw std::invalid_argument("improper transfer function");
  const std::vector<std::complex<double>> poles = Roots(den);
  StepResponse response;
  response.stable = std::all_of(poles.begin(), poles.end(), [](const auto& p) { return p.real() < 0.0; });
  double fastest = 1e-3, slowest_decay = std::numeric_limits<double>::infinity();
  for (const auto& p : poles) {
    fastest = std::max(fastest, std::abs(p));
    if (p.real() < 0.0) slowest_decay = std::min(slowest_decay, -p.real());
  }
  if (time_step_s <= 0.0) time_step_s = std::min(1e-3, 0.02 / fastest);
  if (duration_s <= 0.0) {
    duration_s = std::isfinite(slowest_decay) ? std::clamp(12.0 / slowest_decay, 5.0, 400.0) : 20.0;
  }
  response.time_step_s = time_step_s;
  response.final_value = response.stable ? system.DcGain() : kNaN;

  const auto steps = static_cast<std::size_t>(std::ceil(duration_s / time_step_s));
  response.output.reserve(steps + 1);
  // Normalise: monic denominator; split off direct feedthrough d.
  num.resize(den.size(), 0.0);
  const double lead = den.back();
  const double feedthrough = num[order] / lead;
  if (order == 0) {
    response.output.assign(steps + 1, feedthrough);
    response.output[0] = feedthrough;
    return response;
  }
  const auto n = static_cast<Eigen::Index>(order);
  // Controllable canonical form: x' = A x + B u, y = C x + d u.
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (Eigen::Index i = 0; i + 1 < n; ++i) augmented(i, i + 1) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) augmented(n - 1, i) = -den[static_cast<std::size_t>(i)] / lead;
  augmented(n - 1, n) = 1.0;  // B = e_n
  Eigen::RowVectorXd c(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    c(i) = num[static_cast<std::size_t>(i)] / lead - feedthrough * den[static_cast<std::size_t>(i)] / lead;
  }
  const Eigen::MatrixXd discrete = MatrixExponential(augmented * time_step_s);
  const Eigen::MatrixXd phi = discrete.topLeftCorner(n, n);
  const Eigen::VectorXd gamma = discrete.topRightCorner(n, 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  response.output.push_back(feedthrough);  // y(0+) for a unit step
  for (std::size_t k = 1; k <= steps; ++k) {
    x = phi * x + gamma;
    response.output.push_back(c.dot(x) + feedthrough);
  }
  return response;
}

StepResponseMetrics ComputeStepMetrics(const StepResponse& response) {
  StepResponseMetrics m;
  const std::vector<double>& y = response.output;
  const double dt = response.time_step_s;
  const double yf = response.final_value;
  m.final_value = yf;
  if (!response.stable || y.empty() || !std::isfinite(yf) || yf == 0.0) {
    m.overshoot_percent = m.peak_time_s = m.rise_time_10_90_s = m.rise_time_0_100_s = kNaN;
    m.settling_time_2_percent_s = m.settling_time_5_percent_s = kNaN;
    m.decay_ratio = m.first_peak_time_s = m.oscillation_period_s = kNaN;
    return m;
  }
  // Work on y / y_f so a negative final value behaves like a positive one.
  std::vector<double> normalised(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) normalised[k] = y[k] / yf;
  const auto peak = std::max_element(normalised.begin(), normalised.end());
  const double peak_value = *peak;
  m.overshoot_percent = std::max(0.0, 100.0 * (peak_value - 1.0));
  m.peak_time_s = peak_value > 1.0 ? static_cast<double>(peak - normalised.begin()) * dt : kNaN;
  m.rise_time_10_90_s = FirstCrossing(normalised, dt, 0.9) - FirstCrossing(normalised, dt, 0.1);
  m.rise_time_0_100_s = FirstCrossing(normalised, dt, 1.0);
  m.settling_time_2_percent_s = SettlingTime(normalised, dt, 1.0, 0.02);
  m.settling_time_5_percent_s = SettlingTime(normalised, dt, 1.0, 0.05);
  // Peaks: the maximum of each excursion above the final value (excursions
  // smaller than 1e-9 y_f are rounding, not oscillation).
  constexpr double kEpsilon = 1e-9;
  std::vector<std::size_t> maxima;
  bool inside = false;
  for (std::size_t k = 0; k < normalised.size() && maxima.size() <= 2; ++k) {
    if (normalised[k] > 1.0 + kEpsilon) {
      if (!inside) maxima.push_back(k);
      inside = true;
      if (normalised[k] > normalised[maxima.back()]) maxima.back() = k;
    } else {
      inside = false;
    }
  }
  m.first_peak_time_s = maxima.empty() ? kNaN : static_cast<double>(maxima[0]) * dt;
  if (maxima.size() >= 2) {
    m.decay_ratio = (normalised[maxima[1]] - 1.0) / (normalised[maxima[0]] - 1.0);
    m.oscillation_period_s = static_cast<double>(maxima[1] - maxima[0]) * dt;
  } else {
    m.decay_ratio = 0.0;
    m.oscillation_period_s = kNaN;
  }
  return m;
}

}  // namespace ridgeline::gnc
