#pragma once
/// @file
/// Three-axis magnetometer: the world field seen in the body frame, plus a
/// hard-iron offset and white noise.
///
///   m_k = R^T B_world + b_hard + n_k,  n_k ~ N(0, (N sqrt(rate))^2) per axis.

#include <Eigen/Core>
#include <array>

#include "core/field_error.h"
#include "core/random_stream.h"
#include "vehicle/sample_clock.h"
#include "vehicle/vehicle_state.h"

namespace ridgeline::vehicle {

/// One magnetometer sample.
struct MagnetometerSample {
  double time_s = 0.0;                                         ///< Sample time [s].
  Eigen::Vector3d field_body_gauss = Eigen::Vector3d::Zero();  ///< Measured field, body FLU [gauss].
};

/// Defaults: 100 Hz and 4e-4 gauss/sqrt(Hz) (a typical consumer part); the world field is
/// a mid-latitude one (0.48 gauss, 66 degrees inclination, no declination),
/// chosen.
struct MagnetometerConfig {
  double rate_hz = 100.0;                                             ///< Sample rate [Hz].
  double noise_density_gauss_sqrt_hz = 4.0e-4;                        ///< White noise density [gauss/sqrt(Hz)].
  std::array<double, 3> earth_field_world_gauss{0.0, 0.195, -0.438};  ///< Field, world ENU [gauss].
  std::array<double, 3> hard_iron_offset_body_gauss{0.0, 0.0, 0.0};   ///< Constant offset, body FLU [gauss].
  double latency_s = 0.0;                                             ///< Delay from measurement to delivery [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("noise_density_gauss_sqrt_hz", noise_density_gauss_sqrt_hz);
    visitor.Optional("earth_field_world_gauss", earth_field_world_gauss);
    visitor.Optional("hard_iron_offset_body_gauss", hard_iron_offset_body_gauss);
    visitor.Optional("latency_s", latency_s);
  }
  FieldErrors Validate(double physics_rate_hz) const;
};

/// Samples the field at its rate from its own stream.
class Magnetometer {
 public:
  Magnetometer(const MagnetometerConfig& config, RandomStream noise);
  bool Due(double time_s) { return clock_.Due(time_s); }
  MagnetometerSample Sample(const VehicleState& state);
  const MagnetometerConfig& config() const { return config_; }

 private:
  MagnetometerConfig config_;
  RandomStream noise_;
  SampleClock clock_;
  double sigma_gauss_;
  Eigen::Vector3d field_world_;
  Eigen::Vector3d hard_iron_;
};

}  // namespace ridgeline::vehicle
