#pragma once
/// @file
/// Strapdown IMU: three-axis gyroscope and accelerometer with white noise,
/// bias instability (random walk or Gauss-Markov), turn-on bias, scale factor,
/// saturation, quantisation and latency.
///
/// Measurement model per axis (gyro and accelerometer alike):
///   y_k = Q(clamp((1 + s) x_k + b_0 + b_k + n_k, -range, +range))
/// with x the truth, s the scale-factor error, b_0 the turn-on bias drawn once
/// per flight from N(0, sigma_0^2), b_k the bias process (GaussMarkov: random
/// walk of intensity K, optionally with correlation time tau), n_k white noise
/// of standard deviation N sqrt(rate) (N the noise density), Q rounding to the
/// resolution. Allan deviation: sigma(tau) = N / sqrt(tau) (white) and
/// K sqrt(tau / 3) (bias random walk).

#include <array>

#include "core/field_error.h"
#include "core/random_stream.h"
#include "vehicle/gauss_markov.h"
#include "vehicle/quadrotor_dynamics.h"
#include "vehicle/sample_clock.h"

namespace ridgeline::vehicle {

/// MPU9250-class defaults: white noise densities per datasheet;
/// saturation at +-2000 deg/s and +-16 g as PX4 configures the part. The
/// error sources the paper's estimator has no state for default to 0 (off) so
/// that the paper's flights keep their behaviour: bias random walk (PX4 SITL
/// iris: gyro 3.8785e-5 rad/s^2/sqrt(Hz), 1000 s; accel 6e-3 m/s^3/sqrt(Hz),
/// 300 s), turn-on bias (PX4: 0.0087 rad/s, 0.196 m/s^2), scale factor and
/// 16-bit quantisation (gyro 1.0653e-3 rad/s, accel 4.7884e-3 m/s^2 per LSB).
/// docs/vehicle.md lists a JSON block that switches them all on.
struct ImuConfig {
  double rate_hz = 1000.0;                            ///< Sample rate [Hz].
  double gyro_noise_density_rad_s_sqrt_hz = 1.75e-4;  ///< Gyro white noise [rad/s/sqrt(Hz)].
  double accel_noise_density_m_s2_sqrt_hz = 2.9e-3;   ///< Accelerometer white noise [m/s^2/sqrt(Hz)].
  double gyro_bias_random_walk_rad_s2_sqrt_hz = 0.0;  ///< Gyro bias random walk K (PX4: 3.8785e-5) [rad/s^2/sqrt(Hz)].
  double accel_bias_random_walk_m_s3_sqrt_hz = 0.0;   ///< Accel bias random walk K (PX4: 6e-3) [m/s^3/sqrt(Hz)].
  double gyro_bias_correlation_time_s = 1000.0;       ///< Gyro bias correlation time; 0 = pure random walk [s].
  double accel_bias_correlation_time_s = 300.0;       ///< Accel bias correlation time; 0 = pure random walk [s].
  double gyro_turn_on_bias_std_rad_s = 0.0;           ///< Per-flight constant gyro bias, 1 sigma per axis [rad/s].
  double accel_turn_on_bias_std_m_s2 = 0.0;           ///< Per-flight constant accel bias, 1 sigma per axis [m/s^2].
  double gyro_scale_factor_error = 0.0;               ///< Gyro scale-factor error s (output (1 + s) x) [-].
  double accel_scale_factor_error = 0.0;              ///< Accel scale-factor error s [-].
  double gyro_range_rad_s = 34.906585;                ///< Gyro saturation, +-2000 deg/s [rad/s].
  double accel_range_m_s2 = 156.9064;                 ///< Accel saturation, +-16 g [m/s^2].
  double gyro_resolution_rad_s = 0.0;                 ///< Gyro LSB; 0 = none (16-bit at 2000 deg/s: 1.0653e-3) [rad/s].
  double accel_resolution_m_s2 = 0.0;                 ///< Accel LSB; 0 = none (16-bit at 16 g: 4.7884e-3) [m/s^2].
  double latency_s = 0.0;                             ///< Delay from measurement to delivery [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("gyro_noise_density_rad_s_sqrt_hz", gyro_noise_density_rad_s_sqrt_hz);
    visitor.Optional("accel_noise_density_m_s2_sqrt_hz", accel_noise_density_m_s2_sqrt_hz);
    visitor.Optional("gyro_bias_random_walk_rad_s2_sqrt_hz", gyro_bias_random_walk_rad_s2_sqrt_hz);
    visitor.Optional("accel_bias_random_walk_m_s3_sqrt_hz", accel_bias_random_walk_m_s3_sqrt_hz);
    visitor.Optional("gyro_bias_correlation_time_s", gyro_bias_correlation_time_s);
    visitor.Optional("accel_bias_correlation_time_s", accel_bias_correlation_time_s);
    visitor.Optional("gyro_turn_on_bias_std_rad_s", gyro_turn_on_bias_std_rad_s);
    visitor.Optional("accel_turn_on_bias_std_m_s2", accel_turn_on_bias_std_m_s2);
    visitor.Optional("gyro_scale_factor_error", gyro_scale_factor_error);
    visitor.Optional("accel_scale_factor_error", accel_scale_factor_error);
    visitor.Optional("gyro_range_rad_s", gyro_range_rad_s);
    visitor.Optional("accel_range_m_s2", accel_range_m_s2);
    visitor.Optional("gyro_resolution_rad_s", gyro_resolution_rad_s);
    visitor.Optional("accel_resolution_m_s2", accel_resolution_m_s2);
    visitor.Optional("latency_s", latency_s);
  }
  /// `physics_rate_hz` bounds the sample rate.
  FieldErrors Validate(double physics_rate_hz) const;
};

/// One IMU output, body FLU.
struct ImuSample {
  double time_s = 0.0;                                               ///< Sample time [s].
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  ///< Gyro [rad/s].
  Eigen::Vector3d specific_force_m_s2 = Eigen::Vector3d::Zero();     ///< Accelerometer [m/s^2]; +g on z at rest.
};

/// Samples gyro and accelerometer; per-sample white noise sigma = density sqrt(rate).
/// White noise comes from the stream passed in; the bias processes and turn-on biases draw from streams
/// derived from it, so switching them on leaves the white noise unchanged.
class Imu {
 public:
  Imu(const ImuConfig& config, RandomStream noise);
  bool Due(double time_s) { return clock_.Due(time_s); }
  double period_s() const { return clock_.period_s(); }
  /// Measures the truth in `state` with the world acceleration v' [m/s^2]
  /// (vehicle::ComputeAcceleration) giving the specific force.
  ImuSample Sample(const VehicleModel& model, const VehicleState& state, const Eigen::Vector3d& acceleration_m_s2);
  /// Measures given truths at `time_s`: body rates [rad/s] and specific force [m/s^2], body FLU.
  ImuSample Measure(double time_s, const Eigen::Vector3d& angular_velocity_rad_s,
                    const Eigen::Vector3d& specific_force_m_s2);
  /// Current total gyro bias (turn-on + process) per axis [rad/s].
  Eigen::Vector3d gyro_bias_rad_s() const;
  /// Current total accelerometer bias per axis [m/s^2].
  Eigen::Vector3d accel_bias_m_s2() const;
  const ImuConfig& config() const { return config_; }

 private:
  ImuConfig config_;
  RandomStream noise_;
  RandomStream bias_noise_;
  SampleClock clock_;
  double gyro_sigma_;
  double accel_sigma_;
  std::array<GaussMarkov, 3> gyro_bias_;
  std::array<GaussMarkov, 3> accel_bias_;
  Eigen::Vector3d gyro_turn_on_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_turn_on_bias_ = Eigen::Vector3d::Zero();
  bool bias_processes_on_ = false;
};

/// Rounds `value` to a multiple of `resolution` (0 = unchanged) after clamping to +-`range`.
double SaturateAndQuantise(double value, double range, double resolution);

}  // namespace ridgeline::vehicle
