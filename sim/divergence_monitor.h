#pragma once
/// @file
/// Divergence of a flight, checked after every physics step (the
/// CheckDivergence stage of sim/flight.h): the flight ends with outcome "diverged" and a
/// reason (docs/reliability.md, "Divergent flights") instead of flying on in
/// a non-physical state, aborting the campaign, or poisoning the statistics
/// (results/flight_table_loader.h keeps a diverged flight's outcome in the
/// rates and drops its metrics).
///
/// Reasons (DivergenceReason; their record names in quotes), tested in this
/// order after each step:
///   "non_finite"     a state component (position, velocity, attitude, rate) is NaN or inf;
///   "motor_runaway"  a rotor command is non-finite, a rotor speed exceeds the
///                    model's motor_speed_max_rad_s, or a rotor command has stayed
///                    pinned at motor_speed_min_rad_s or motor_speed_max_rad_s
///                    for longer than max_motor_pinned_s;
///   "angular_rate"   |body angular rate| > max_angular_rate_rad_s;
///   "tilt"           angle between body z and world up > max_tilt_deg
///                    (cos tilt = R(2,2) of the body->world rotation).

#include <array>
#include <string>

#include "core/field_error.h"
#include "vehicle/vehicle_model.h"
#include "vehicle/vehicle_state.h"

namespace ridgeline::sim {

/// Why a flight diverged.
enum class DivergenceReason {
  kNone,          ///< Not diverged.
  kNonFinite,     ///< "non_finite".
  kMotorRunaway,  ///< "motor_runaway".
  kAngularRate,   ///< "angular_rate".
  kTilt,          ///< "tilt".
};

/// The record name of `reason` ("" for kNone).
const char* DivergenceReasonName(DivergenceReason reason);

/// The scenario's "divergence" section: when a flight counts as diverged.
struct DivergenceLimits {
  double max_tilt_deg = 90.0;            ///< Largest tilt of body z from world up [deg], (0, 180].
  double max_angular_rate_rad_s = 35.0;  ///< Largest body rate, about a MEMS gyro's 2000 deg/s full scale [rad/s].
  double max_motor_pinned_s = 5.0;       ///< Longest a rotor command may stay at its min or max [s]; 0 = no check.

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("max_tilt_deg", max_tilt_deg);
    visitor.Optional("max_angular_rate_rad_s", max_angular_rate_rad_s);
    visitor.Optional("max_motor_pinned_s", max_motor_pinned_s);
  }
  FieldErrors Validate() const;
};

/// Watches one flight's state and rotor commands step by step.
class DivergenceMonitor {
 public:
  DivergenceMonitor(const DivergenceLimits& limits, const vehicle::VehicleModel& model);

  /// The divergence reason of the state just stepped to with rotor commands
  /// `command_rad_s` held over the step, or kNone when the flight may go on.
  /// Call once per physics step (pinned time is counted in steps of the model's time step).
  DivergenceReason Check(const vehicle::VehicleState& state, const std::array<double, 4>& command_rad_s);

  /// Smallest envelope margin [-] of every state checked so far (1 before the
  /// first): per step the least of 1 - |rate| / max_angular_rate_rad_s,
  /// 1 - tilt / max_tilt_deg and, with the pinned check on, 1 - pinned steps /
  /// (allowed pinned steps + 1); at most 0 at a step Check() reports a
  /// divergence for (a non-finite state and a runaway rotor have no distance
  /// to a limit and give 0), positive at every other step.
  double min_margin() const;

 private:
  DivergenceReason Classify(const vehicle::VehicleState& state, const std::array<double, 4>& command_rad_s);
  double Margin(const vehicle::VehicleState& state) const;
  /// The least margin of the nominal steps from their extremes (each term is
  /// monotone in its extreme, so the least of the per-step margins).
  double NominalMargin() const;

  double cos_max_tilt_;
  double max_rate_squared_;
  double max_rate_;
  double max_tilt_rad_;
  double min_margin_ = 1.0;
  long max_pinned_steps_;  ///< max_motor_pinned_s in whole physics steps; < 0 = no check.
  double speed_min_rad_s_;
  double speed_max_rad_s_;
  std::array<long, 4> pinned_steps_{};
  // Extremes over the steps Check() found nominal.
  bool any_nominal_ = false;
  double max_rate_squared_seen_ = 0.0;
  double min_cos_tilt_seen_ = 1.0;
  long max_pinned_seen_ = 0;
};

}  // namespace ridgeline::sim
