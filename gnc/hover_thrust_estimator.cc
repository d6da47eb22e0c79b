#include "gnc/hover_thrust_estimator.h"

#include <cmath>

namespace ridgeline::gnc {

FieldErrors HoverThrustEstimatorConfig::Validate() const {
  FieldErrors errors;
  RequireNonNegative("process_noise_per_sqrt_s", process_noise_per_sqrt_s, &errors);
  RequirePositive("acceleration_noise_m_s2", acceleration_noise_m_s2, &errors);
  RequirePositive("innovation_gate_sigma", innovation_gate_sigma, &errors);
  RequirePositive("initial_std_fraction", initial_std_fraction, &errors);
  RequireNonNegative("thrust_time_constant_s", thrust_time_constant_s, &errors);
  return errors;
}

HoverThrustEstimator::HoverThrustEstimator(const HoverThrustEstimatorConfig& config, double initial_hover_thrust_n,
                                           double gravity_m_s2)
    : config_(config),
      nominal_n_(initial_hover_thrust_n),
      gravity_m_s2_(gravity_m_s2),
      hover_thrust_n_(initial_hover_thrust_n),
      variance_(std::pow(config.initial_std_fraction * initial_hover_thrust_n, 2)),
      modelled_thrust_n_(initial_hover_thrust_n) {}

void HoverThrustEstimator::Update(double thrust_n, double cos_tilt, double vertical_acceleration_m_s2, double dt_s) {
  variance_ += std::pow(config_.process_noise_per_sqrt_s * nominal_n_, 2) * dt_s;
  // The thrust the motors make now: the command held over dt_s through the lag (exact for a held input).
  modelled_thrust_n_ =
      config_.thrust_time_constant_s > 0.0
          ? thrust_n + (modelled_thrust_n_ - thrust_n) * std::exp(-dt_s / config_.thrust_time_constant_s)
          : thrust_n;
  const double vertical_thrust = modelled_thrust_n_ * cos_tilt;
  const double predicted = gravity_m_s2_ * (vertical_thrust / hover_thrust_n_ - 1.0);
  const double h = -gravity_m_s2_ * vertical_thrust / (hover_thrust_n_ * hover_thrust_n_);
  const double innovation = vertical_acceleration_m_s2 - predicted;
  const double s = h * variance_ * h + config_.acceleration_noise_m_s2 * config_.acceleration_noise_m_s2;
  if (!(innovation * innovation <= config_.innovation_gate_sigma * config_.innovation_gate_sigma * s)) {  // NaN too
    ++rejected_count_;
    return;
  }
  const double gain = variance_ * h / s;
  hover_thrust_n_ += gain * innovation;
  variance_ *= (1.0 - gain * h);
  // Keep the estimate physical: within a factor 2 of nominal.
  hover_thrust_n_ = std::fmin(std::fmax(hover_thrust_n_, 0.5 * nominal_n_), 2.0 * nominal_n_);
}

}  // namespace ridgeline::gnc
