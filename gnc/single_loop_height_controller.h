#pragma once
/// @file
/// The paper's single-loop height PID with gravity compensation (`pid`).
///
///   u = Kp (e + (1/Ti) integral(e) dt - Td dh/dt),  e = h_set - h,  thrust = m g + K u
/// with dh/dt the estimator's vertical velocity: derivative on measurement.
/// A terrain step moves the measured h but not the estimated velocity, so a
/// box edge produces no derivative kick, and no raw range noise is
/// differentiated. (A filtered derivative of the error, the textbook form,
/// is unstable with the paper's Td = 2.74 s unless its filter constant is
/// below about 0.03 s, where its noise gain Kp Td / Tf exceeds 0.8 per metre;
/// see docs/gnc.md.)

#include "gnc/height_controller.h"
#include "gnc/pid_controller.h"

namespace ridgeline::gnc {

/// Defaults: the paper's published gains (section 4.1).
struct SingleLoopHeightConfig {
  PidGains gains{0.009267, 12.5, 2.7398};  ///< Kp [1/m], Ti [s], Td [s].
  double max_thrust_rate_n_s = 0.0;        ///< Slew limit of the thrust command; 0 = none [N/s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("gains", gains);
    visitor.Optional("max_thrust_rate_n_s", max_thrust_rate_n_s);
  }
  FieldErrors Validate() const {
    FieldErrors errors;
    AppendNested("gains", gains.Validate(), &errors);
    RequireNonNegative("max_thrust_rate_n_s", max_thrust_rate_n_s, &errors);
    return errors;
  }
};

class SingleLoopHeightController final : public HeightController {
 public:
  SingleLoopHeightController(const SingleLoopHeightConfig& config, const ThrustLimits& limits);
  HeightCommand Update(double height_setpoint_m, const HeightEstimate& estimate, double dt_s) override;
  std::string name() const override { return "pid"; }

 private:
  /// u limited to max_increment_rate_1_s_ from the previous command.
  double SlewLimit(double u, double dt_s);
  ThrustLimits limits_;
  double max_increment_rate_1_s_;  ///< max_thrust_rate_n_s / K; 0 = none [1/s].
  double last_increment_ = 0.0;    ///< Previous u (slew limit).
  PidController pid_;
};

}  // namespace ridgeline::gnc
