#include "gnc/autopilot_height_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ridgeline::gnc {

FieldErrors AutopilotHeightConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("height_gain_1_s", height_gain_1_s, &errors);
  RequirePositive("velocity_p_1_s", velocity_p_1_s, &errors);
  RequireNonNegative("velocity_i_1_s2", velocity_i_1_s2, &errors);
  RequireNonNegative("velocity_d", velocity_d, &errors);
  RequirePositive("acceleration_filter_hz", acceleration_filter_hz, &errors);
  RequirePositive("max_climb_rate_m_s", max_climb_rate_m_s, &errors);
  RequirePositive("max_descent_rate_m_s", max_descent_rate_m_s, &errors);
  RequireInRange("min_cos_tilt", min_cos_tilt, 0.05, 1.0, &errors);
  RequireNonNegative("max_thrust_rate_n_s", max_thrust_rate_n_s, &errors);
  AppendNested("hover_thrust", hover_thrust.Validate(), &errors);
  return errors;
}

namespace {

/// Standard-form gains of a_set = P e + I integral(e) - D a: Kp = P, Ti = P/I, Td = D/P.
PidGains VelocityGains(const AutopilotHeightConfig& config) {
  return PidGains{config.velocity_p_1_s,
                  config.velocity_i_1_s2 > 0.0 ? config.velocity_p_1_s / config.velocity_i_1_s2 : 0.0,
                  config.velocity_d / config.velocity_p_1_s};
}

}  // namespace

AutopilotHeightController::AutopilotHeightController(const AutopilotHeightConfig& config, const ThrustLimits& limits,
                                                     double gravity_m_s2)
    : config_(config),
      limits_(limits),
      gravity_m_s2_(gravity_m_s2),
      // Acceleration the thrust envelope allows at hover attitude.
      velocity_pid_(VelocityGains(config), gravity_m_s2 * (limits.min_thrust_n / limits.hover_thrust_n - 1.0),
                    gravity_m_s2 * (limits.max_thrust_n / limits.hover_thrust_n - 1.0)),
      hover_(config.hover_thrust, limits.hover_thrust_n, gravity_m_s2),
      last_thrust_n_(limits.hover_thrust_n) {}

HeightCommand AutopilotHeightController::Update(double height_setpoint_m, const HeightEstimate& estimate, double dt_s) {
  if (config_.estimate_hover_thrust) {
    hover_.Update(last_thrust_n_, estimate.cos_tilt, estimate.vertical_acceleration_m_s2, dt_s);
  }
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.acceleration_filter_hz * dt_s);
  filtered_acceleration_m_s2_ += alpha * (estimate.vertical_acceleration_m_s2 - filtered_acceleration_m_s2_);

  const double velocity_setpoint =
      std::clamp(config_.height_gain_1_s * (height_setpoint_m - estimate.height_above_ground_m),
                 -config_.max_descent_rate_m_s, config_.max_climb_rate_m_s);
  const double acceleration_setpoint =
      velocity_pid_.Update(velocity_setpoint - estimate.vertical_velocity_m_s, filtered_acceleration_m_s2_, dt_s);
  const double hover = config_.estimate_hover_thrust ? hover_.hover_thrust_n() : limits_.hover_thrust_n;
  const double cos_tilt = std::max(estimate.cos_tilt, config_.min_cos_tilt);
  double thrust = hover * (1.0 + acceleration_setpoint / gravity_m_s2_) / cos_tilt;
  if (config_.max_thrust_rate_n_s > 0.0) {
    const double step = config_.max_thrust_rate_n_s * dt_s;
    thrust = std::clamp(thrust, last_thrust_n_ - step, last_thrust_n_ + step);
  }
  const bool saturated = thrust > limits_.max_thrust_n || thrust < limits_.min_thrust_n || velocity_pid_.saturated();
  thrust = std::clamp(thrust, limits_.min_thrust_n, limits_.max_thrust_n);
  last_thrust_n_ = thrust;
  HeightCommand command = MakeHeightCommand(limits_, (thrust - limits_.hover_thrust_n) / limits_.thrust_gain_n,
                                            saturated, velocity_setpoint);
  return command;
}

}  // namespace ridgeline::gnc
