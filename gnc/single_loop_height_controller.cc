#include "gnc/single_loop_height_controller.h"

#include <cmath>

namespace ridgeline::gnc {

SingleLoopHeightController::SingleLoopHeightController(const SingleLoopHeightConfig& config,
                                                       const ThrustLimits& limits)
    : limits_(limits),
      pid_(config.gains, limits.min_increment(), limits.max_increment()) {}

HeightCommand SingleLoopHeightController::Update(double height_setpoint_m,
                                                 const HeightEstimate& estimate, double dt_s) {
  const double error = height_setpoint_m - estimate.height_above_ground_m;
  const double u = pid_.Update(error, estimate.vertical_velocity_m_s, dt_s);
  return MakeHeightCommand(limits_, u, pid_.saturated(), std::nan(""));
}

}  // namespace ridgeline::gnc
