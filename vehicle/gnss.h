#pragma once
/// @file
/// GNSS receiver output (the receiver model itself comes with the sensor-fidelity work).

#include <Eigen/Core>

namespace ridgeline::vehicle {

/// One GNSS fix as delivered to the estimator.
struct GnssSample {
  double time_s = 0.0;          ///< Time the fix is delivered (measurement time + latency) [s].
  double measured_at_s = 0.0;   ///< Time the fix describes [s].
  bool valid = false;           ///< False during an outage.
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< Antenna position, world ENU [m].
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< Velocity, world ENU [m/s].
  double horizontal_accuracy_m = 1.0;  ///< Reported 1-sigma horizontal position accuracy [m].
  double vertical_accuracy_m = 2.0;    ///< Reported 1-sigma vertical position accuracy [m].
  double speed_accuracy_m_s = 0.3;     ///< Reported 1-sigma velocity accuracy [m/s].
};

}  // namespace ridgeline::vehicle
