#pragma once
/// @file
/// Control allocation (the mixer): collective thrust and body torques -> rotor
/// speed commands for the quad-X of vehicle_model.h.
///
///   [Omega_1^2 .. Omega_4^2]^T = A^-1 [f_t, tau_x, tau_y, tau_z]^T
/// each clamped to [Omega_min^2, Omega_max^2] (saturation priority comes
/// with the controller-variants work), then Omega_i = sqrt(.).

#include <Eigen/Core>
#include <array>

#include "vehicle/vehicle_model.h"

namespace ridgeline::gnc {

/// Result of one allocation.
struct AllocationResult {
  std::array<double, 4> motor_speed_command_rad_s{};  ///< Rotor speed commands [rad/s].
  bool saturated = false;  ///< True when any rotor hit its speed limit.
};

class ControlAllocator {
 public:
  explicit ControlAllocator(const vehicle::VehicleModel& model);
  /// Rotor commands for `thrust_n` [N] and `torque_n_m` (body FLU) [N m].
  AllocationResult Allocate(double thrust_n, const Eigen::Vector3d& torque_n_m) const;

 private:
  Eigen::Matrix4d inverse_allocation_;
  double min_squared_;
  double max_squared_;
};

}  // namespace ridgeline::gnc
