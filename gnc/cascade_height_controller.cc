#include "gnc/cascade_height_controller.h"

#include <algorithm>

namespace ridgeline::gnc {

FieldErrors CascadeHeightConfig::Validate() const {
  FieldErrors errors;
  AppendNested("outer", outer.Validate(), &errors);
  AppendNested("inner", inner.Validate(), &errors);
  RequirePositive("max_climb_rate_m_s", max_climb_rate_m_s, &errors);
  RequirePositive("max_descent_rate_m_s", max_descent_rate_m_s, &errors);
  RequireNonNegative("max_thrust_rate_n_s", max_thrust_rate_n_s, &errors);
  return errors;
}

CascadeHeightController::CascadeHeightController(const CascadeHeightConfig& config, const ThrustLimits& limits)
    : limits_(limits),
      max_increment_rate_1_s_(config.max_thrust_rate_n_s / limits.thrust_gain_n),
      outer_(config.outer, -config.max_descent_rate_m_s, config.max_climb_rate_m_s),
      inner_(config.inner, limits.min_increment(), limits.max_increment()) {}

double CascadeHeightController::SlewLimit(double u, double dt_s) {
  if (max_increment_rate_1_s_ > 0.0) {
    const double step = max_increment_rate_1_s_ * dt_s;
    u = std::clamp(u, last_increment_ - step, last_increment_ + step);
  }
  last_increment_ = u;
  return u;
}

HeightCommand CascadeHeightController::Update(double height_setpoint_m, const HeightEstimate& estimate, double dt_s) {
  const double height_error = height_setpoint_m - estimate.height_above_ground_m;
  const double velocity_setpoint = outer_.Update(height_error, estimate.vertical_velocity_m_s, dt_s);
  const double velocity_error = velocity_setpoint - estimate.vertical_velocity_m_s;
  const double u = inner_.Update(velocity_error, estimate.vertical_acceleration_m_s2, dt_s);
  const double limited = SlewLimit(u, dt_s);
  return MakeHeightCommand(limits_, limited, inner_.saturated(), velocity_setpoint);
}

}  // namespace ridgeline::gnc
