#pragma once
/// @file
/// The paper's cascade height controller (`cascade`): height -> vertical velocity.
///
///   outer: w_set = Kp2 (e_h + (1/Ti2) integral(e_h) dt - Td2 dh/dt),  clamped to the climb limits
///   inner: u     = Kp1 (e_w + (1/Ti1) integral(e_w) dt - Td1 dw/dt),  e_w = w_set - w
/// dh/dt is the estimated vertical velocity and dw/dt the low-passed
/// accelerometer vertical acceleration (derivatives on measurement).

#include "gnc/height_controller.h"
#include "gnc/pid_controller.h"

namespace ridgeline::gnc {

/// Defaults: the paper's published gains (section 4.1).
struct CascadeHeightConfig {
  PidGains outer{3.8235, 5.1282, 0.04875};  ///< Height loop: Kp2 [1/s], Ti2 [s], Td2 [s].
  PidGains inner{0.037975, 0.117, 0.039};   ///< Velocity loop: Kp1 [s/m], Ti1 [s], Td1 [s].
  double max_climb_rate_m_s = 3.0;          ///< Upper limit on w_set [m/s] (PX4's default climb limit).
  double max_descent_rate_m_s = 3.0;        ///< Lower limit on w_set is minus this [m/s].
  double max_thrust_rate_n_s = 0.0;         ///< Slew limit of the thrust command; 0 = none [N/s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("outer", outer);
    visitor.Optional("inner", inner);
    visitor.Optional("max_climb_rate_m_s", max_climb_rate_m_s);
    visitor.Optional("max_descent_rate_m_s", max_descent_rate_m_s);
    visitor.Optional("max_thrust_rate_n_s", max_thrust_rate_n_s);
  }
  FieldErrors Validate() const;
};

class CascadeHeightController final : public HeightController {
 public:
  CascadeHeightController(const CascadeHeightConfig& config, const ThrustLimits& limits);
  HeightCommand Update(double height_setpoint_m, const HeightEstimate& estimate, double dt_s) override;
  std::string name() const override { return "cascade"; }

 private:
  /// u limited to max_increment_rate_1_s_ from the previous command.
  double SlewLimit(double u, double dt_s);
  ThrustLimits limits_;
  double max_increment_rate_1_s_;  ///< max_thrust_rate_n_s / K; 0 = none [1/s].
  double last_increment_ = 0.0;    ///< Previous u (slew limit).
  PidController outer_;
  PidController inner_;
};

}  // namespace ridgeline::gnc
