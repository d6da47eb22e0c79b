#pragma once
/// @file
/// Common-autopilot height controller (`autopilot`, PX4 multicopter position
/// control defaults):
///
///   w_set = clamp(Kh (h_set - h), -max_descent, +max_climb)          height P
///   a_set = Kp (e_w + (1/Ti) integral(e_w) dt) - Kd a_f               vertical-velocity PID
///           (e_w = w_set - w; D on the measured acceleration a_f, low-passed)
///   T     = T_h (1 + a_set / g) / cos(tilt)                          thrust, tilt compensated
/// T_h from a hover-thrust estimator (hover_thrust_estimator.h). The
/// integrator freezes while the thrust is saturated in the error's direction
/// (PidController's conditional integration); T is clamped to the thrust
/// limits and slewed at most max_thrust_rate_n_s.

#include "gnc/height_controller.h"
#include "gnc/hover_thrust_estimator.h"
#include "gnc/pid_controller.h"

namespace ridgeline::gnc {

struct AutopilotHeightConfig {
  double height_gain_1_s = 1.0;         ///< Kh (PX4 MPC_Z_P 1.0) [1/s].
  double velocity_p_1_s = 4.0;          ///< P of the velocity loop (PX4 MPC_Z_VEL_P_ACC 4.0) [1/s].
  double velocity_i_1_s2 = 2.0;         ///< I (PX4 MPC_Z_VEL_I_ACC 2.0) [1/s^2].
  double velocity_d = 0.0;              ///< D on measured acceleration (PX4 MPC_Z_VEL_D_ACC 0.0) [-].
  double acceleration_filter_hz = 5.0;  ///< Low-pass of the D term's acceleration [Hz].
  double max_climb_rate_m_s = 3.0;      ///< PX4 MPC_Z_VEL_MAX_UP [m/s].
  double max_descent_rate_m_s = 1.5;    ///< PX4 MPC_Z_VEL_MAX_DN [m/s].
  double min_cos_tilt = 0.5;            ///< Tilt compensation stops growing beyond 60 degrees [-].
  double max_thrust_rate_n_s = 0.0;     ///< Slew limit of the thrust command; 0 = none [N/s].
  bool estimate_hover_thrust = true;    ///< Run the hover-thrust estimator (else T_h = m g).
  HoverThrustEstimatorConfig hover_thrust;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("height_gain_1_s", height_gain_1_s);
    visitor.Optional("velocity_p_1_s", velocity_p_1_s);
    visitor.Optional("velocity_i_1_s2", velocity_i_1_s2);
    visitor.Optional("velocity_d", velocity_d);
    visitor.Optional("acceleration_filter_hz", acceleration_filter_hz);
    visitor.Optional("max_climb_rate_m_s", max_climb_rate_m_s);
    visitor.Optional("max_descent_rate_m_s", max_descent_rate_m_s);
    visitor.Optional("min_cos_tilt", min_cos_tilt);
    visitor.Optional("max_thrust_rate_n_s", max_thrust_rate_n_s);
    visitor.Optional("estimate_hover_thrust", estimate_hover_thrust);
    visitor.Optional("hover_thrust", hover_thrust);
  }
  FieldErrors Validate() const;
};

class AutopilotHeightController final : public HeightController {
 public:
  AutopilotHeightController(const AutopilotHeightConfig& config, const ThrustLimits& limits,
                            double gravity_m_s2 = 9.81);
  HeightCommand Update(double height_setpoint_m, const HeightEstimate& estimate, double dt_s) override;
  std::string name() const override { return "autopilot"; }
  double hover_thrust_n() const { return hover_.hover_thrust_n(); }

 private:
  AutopilotHeightConfig config_;
  ThrustLimits limits_;
  double gravity_m_s2_;
  PidController velocity_pid_;
  HoverThrustEstimator hover_;
  double filtered_acceleration_m_s2_ = 0.0;  ///< D-term input, low-passed [m/s^2].
  double last_thrust_n_;                     ///< Previous command (slew limit, HTE input) [N].
};

}  // namespace ridgeline::gnc
