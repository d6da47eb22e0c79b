#pragma once
/// @file
/// Three-axis magnetometer output (the sensor model itself comes with the sensor-fidelity work).

#include <Eigen/Core>

namespace ridgeline::vehicle {

/// One magnetometer sample.
struct MagnetometerSample {
  double time_s = 0.0;                                     ///< Sample time [s].
  Eigen::Vector3d field_body_gauss = Eigen::Vector3d::Zero();  ///< Measured field, body FLU [gauss].
};

}  // namespace ridgeline::vehicle
