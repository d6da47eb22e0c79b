#pragma once
/// @file
/// Control allocation (the mixer): collective thrust and body torques -> rotor
/// speed commands for the quad-X of vehicle_model.h.
///
///   [Omega_1^2 .. Omega_4^2]^T = A^-1 [f_t, tau_x, tau_y, tau_z]^T
///     = c 1 + d,  c = f_t / (4 cT) (collective part), d = A^-1 [0, tau]^T (differential part)
/// then Omega_i = sqrt(.). When a rotor would leave [Omega_min^2, Omega_max^2]
/// the saturation priority decides what gives:
///   - clip: each Omega_i^2 clamped on its own (thrust and torques both err);
///   - thrust: c kept, d scaled by the largest alpha in [0, 1] that fits
///     (torque direction kept, magnitude reduced; c itself clamped if needed);
///   - attitude: d kept, c shifted into the feasible band (thrust gives); if
///     even d alone does not fit the band, d is scaled to the band and centred.

#include <Eigen/Core>
#include <array>
#include <string>

#include "core/field_error.h"
#include "vehicle/vehicle_model.h"

namespace ridgeline::gnc {

enum class SaturationPriority { kClip, kThrust, kAttitude };

/// Mixer options.
struct MixerConfig {
  std::string saturation_priority = "clip";  ///< "clip", "thrust" or "attitude".

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("saturation_priority", saturation_priority);
  }
  FieldErrors Validate() const;
  /// The enum of saturation_priority (must be valid).
  SaturationPriority Priority() const;
};

/// Result of one allocation.
struct AllocationResult {
  std::array<double, 4> motor_speed_command_rad_s{};  ///< Rotor speed commands [rad/s].
  bool saturated = false;                             ///< True when any rotor hit its speed limit.
  /// Fraction of the requested torque delivered (1 unless thrust priority scaled it).
  double torque_scale = 1.0;
};

class ControlAllocator {
 public:
  explicit ControlAllocator(const vehicle::VehicleModel& model,
                            SaturationPriority priority = SaturationPriority::kClip);
  /// Rotor commands for `thrust_n` [N] and `torque_n_m` (body FLU) [N m].
  AllocationResult Allocate(double thrust_n, const Eigen::Vector3d& torque_n_m) const;

 private:
  Eigen::Matrix4d inverse_allocation_;
  double min_squared_;
  double max_squared_;
  SaturationPriority priority_;
};

}  // namespace ridgeline::gnc
