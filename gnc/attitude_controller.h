#pragma once
/// @file
/// Attitude control: angle error -> body-rate setpoint -> body torque (Fig. 4's
/// attitude and rate loops).
///
///   omega_set = K_angle (.) 2 sign(q_e,w) vec(q_e),   q_e = q^-1 q_set
///   tau       = K_rate (.) (omega_set - omega) - K_damp (.) d(omega)/dt
/// d(omega)/dt is a first-order-filtered difference of the measured rate.
/// Default gains place the rate loop through the 0.153 s motor lag at about
/// 15 rad/s with damping 0.8 for roll and pitch (K_rate = wn^2 I Tm,
/// K_damp = 2 zeta wn I Tm - I), and yaw at 8 rad/s; see docs/gnc.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/field_error.h"

namespace ridgeline::gnc {

struct AttitudeControllerConfig {
  std::array<double, 3> angle_gain_1_s{5.0, 5.0, 2.5};              ///< K_angle per body axis [1/s].
  std::array<double, 3> rate_gain_n_m_s{0.32, 0.303, 0.185};        ///< K_rate [N m s/rad].
  std::array<double, 3> rate_damping_n_m_s2{0.099, 0.0934, 0.018};  ///< K_damp [N m s^2/rad].
  double rate_derivative_cutoff_hz = 30.0;                          ///< Low-pass on d(omega)/dt [Hz].
  double max_rate_rad_s = 3.0;                                      ///< Clamp on each rate setpoint [rad/s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("angle_gain_1_s", angle_gain_1_s);
    visitor.Optional("rate_gain_n_m_s", rate_gain_n_m_s);
    visitor.Optional("rate_damping_n_m_s2", rate_damping_n_m_s2);
    visitor.Optional("rate_derivative_cutoff_hz", rate_derivative_cutoff_hz);
    visitor.Optional("max_rate_rad_s", max_rate_rad_s);
  }
  FieldErrors Validate() const;
};

class AttitudeController {
 public:
  explicit AttitudeController(const AttitudeControllerConfig& config);

  /// Body torque [N m] to turn `attitude` (body -> world) toward `setpoint`
  /// given measured body rates `rate_rad_s`, `dt_s` after the last call.
  Eigen::Vector3d Update(const Eigen::Quaterniond& setpoint, const Eigen::Quaterniond& attitude,
                         const Eigen::Vector3d& rate_rad_s, double dt_s);

 private:
  AttitudeControllerConfig config_;
  bool has_previous_rate_ = false;
  Eigen::Vector3d previous_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d filtered_rate_derivative_ = Eigen::Vector3d::Zero();
};

}  // namespace ridgeline::gnc
