#include "gnc/single_loop_height_controller.h"

#include <algorithm>

#include <cmath>

namespace ridgeline::gnc {

SingleLoopHeightController::SingleLoopHeightController(const SingleLoopHeightConfig& config, const ThrustLimits& limits)
    : limits_(limits),
      max_increment_rate_1_s_(config.max_thrust_rate_n_s / limits.thrust_gain_n),
      pid_(config.gains, limits.min_increment(), limits.max_increment()) {}

double SingleLoopHeightController::SlewLimit(double u, double dt_s) {
  if (max_increment_rate_1_s_ > 0.0) {
    const double step = max_increment_rate_1_s_ * dt_s;
    u = std::clamp(u, last_increment_ - step, last_increment_ + step);
  }
  last_increment_ = u;
  return u;
}

HeightCommand SingleLoopHeightController::Update(double height_setpoint_m, const HeightEstimate& estimate,
                                                 double dt_s) {
  const double error = height_setpoint_m - estimate.height_above_ground_m;
  const double u = pid_.Update(error, estimate.vertical_velocity_m_s, dt_s);
  const double limited = SlewLimit(u, dt_s);
  return MakeHeightCommand(limits_, limited, pid_.saturated(), std::nan(""));
}

}  // namespace ridgeline::gnc
