#pragma once
/// @file
/// Interface of the height (vertical-channel) controllers.
///
/// Every height controller outputs the paper's collective-thrust increment u:
/// the commanded collective thrust is f_t = m g + K u (gravity compensation
/// plus K = 1542 N per unit u, the open-loop gain of the paper's G_v(s)); the
/// motors then follow through their first-order lag.

#include <memory>
#include <string>

#include "gnc/height_estimate.h"

namespace ridgeline::gnc {

/// One height-controller output.
struct HeightCommand {
  double thrust_increment = 0.0;     ///< u, dimensionless; thrust = m g + K u.
  double collective_thrust_n = 0.0;  ///< m g + K u, clamped to the thrust limits [N].
  /// Inner-loop vertical-velocity setpoint [m/s]; NaN for single-loop controllers.
  double vertical_velocity_setpoint_m_s = 0.0;
  bool saturated = false;  ///< True when the thrust hit a limit this step.
};

/// Thrust envelope the controller works in.
struct ThrustLimits {
  double hover_thrust_n = 0.0;    ///< m g used for gravity compensation [N].
  double min_thrust_n = 0.0;      ///< Lowest collective thrust [N].
  double max_thrust_n = 0.0;      ///< Highest collective thrust [N].
  double thrust_gain_n = 1542.0;  ///< K: thrust per unit u [N].

  /// Range of u that keeps m g + K u inside [min_thrust_n, max_thrust_n].
  double min_increment() const { return (min_thrust_n - hover_thrust_n) / thrust_gain_n; }
  double max_increment() const { return (max_thrust_n - hover_thrust_n) / thrust_gain_n; }
};

/// Command for increment `u`: collective thrust m g + K u.
inline HeightCommand MakeHeightCommand(const ThrustLimits& limits, double u, bool saturated,
                                       double vertical_velocity_setpoint_m_s) {
  HeightCommand command;
  command.thrust_increment = u;
  command.collective_thrust_n = limits.hover_thrust_n + limits.thrust_gain_n * u;
  command.vertical_velocity_setpoint_m_s = vertical_velocity_setpoint_m_s;
  command.saturated = saturated;
  return command;
}

class HeightController {
 public:
  virtual ~HeightController() = default;
  /// One control step: hold `height_setpoint_m` above ground given the
  /// estimator's `estimate`, `dt_s` after the previous call.
  virtual HeightCommand Update(double height_setpoint_m, const HeightEstimate& estimate, double dt_s) = 0;
  /// Name as selected in a spec ("pid", "cascade").
  virtual std::string name() const = 0;
};

}  // namespace ridgeline::gnc
