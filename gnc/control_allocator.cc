#include "gnc/control_allocator.h"

#include <algorithm>
#include <cmath>

#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::gnc {

ControlAllocator::ControlAllocator(const vehicle::VehicleModel& model)
    : inverse_allocation_(vehicle::AllocationMatrix(model).inverse()),
      min_squared_(model.motor_speed_min_rad_s * model.motor_speed_min_rad_s),
      max_squared_(model.motor_speed_max_rad_s * model.motor_speed_max_rad_s) {}

AllocationResult ControlAllocator::Allocate(double thrust_n, const Eigen::Vector3d& torque_n_m) const {
  const Eigen::Vector4d wrench(thrust_n, torque_n_m.x(), torque_n_m.y(), torque_n_m.z());
  const Eigen::Vector4d squared = inverse_allocation_ * wrench;
  AllocationResult result;
  for (int i = 0; i < 4; ++i) {
    const double clamped = std::clamp(squared[i], min_squared_, max_squared_);
    result.saturated = result.saturated || clamped != squared[i];
    result.motor_speed_command_rad_s[i] = std::sqrt(clamped);
  }
  return result;
}

}  // namespace ridgeline::gnc
