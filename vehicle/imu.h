#pragma once
/// @file
/// Strapdown IMU: three-axis gyroscope and accelerometer (white noise only in
/// this version; bias, scale and saturation come with the sensor-fidelity work).

#include "vehicle/quadrotor_dynamics.h"
#include "vehicle/sample_clock.h"
#include "world/field_error.h"
#include "world/random_stream.h"

namespace ridgeline::vehicle {

/// MPU9250-class defaults (field notes): noise densities per datasheet.
struct ImuConfig {
  double rate_hz = 1000.0;                           ///< Sample rate [Hz].
  double gyro_noise_density_rad_s_sqrt_hz = 1.75e-4;  ///< Gyro white noise [rad/s/sqrt(Hz)].
  double accel_noise_density_m_s2_sqrt_hz = 2.9e-3;   ///< Accelerometer white noise [m/s^2/sqrt(Hz)].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("gyro_noise_density_rad_s_sqrt_hz", gyro_noise_density_rad_s_sqrt_hz);
    visitor.Optional("accel_noise_density_m_s2_sqrt_hz", accel_noise_density_m_s2_sqrt_hz);
  }
  FieldErrors Validate(double physics_rate_hz) const;
};

/// One IMU output, body FLU.
struct ImuSample {
  double time_s = 0.0;                                          ///< Sample time [s].
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  ///< Gyro [rad/s].
  Eigen::Vector3d specific_force_m_s2 = Eigen::Vector3d::Zero();     ///< Accelerometer [m/s^2]; +g on z at rest.
};

/// Samples gyro and accelerometer; per-sample white noise sigma = density sqrt(rate).
class Imu {
 public:
  Imu(const ImuConfig& config, RandomStream noise);
  bool Due(double time_s) { return clock_.Due(time_s); }
  double period_s() const { return clock_.period_s(); }
  /// Measures the truth in `state` with the accelerations in `derivative`.
  ImuSample Sample(const VehicleModel& model, const VehicleState& state,
                   const VehicleStateDerivative& derivative);

 private:
  ImuConfig config_;
  RandomStream noise_;
  SampleClock clock_;
  double gyro_sigma_;
  double accel_sigma_;
};

}  // namespace ridgeline::vehicle
