#include "vehicle/imu.h"

#include <algorithm>
#include <cmath>

namespace ridgeline::vehicle {

FieldErrors ImuConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireNonNegative("gyro_noise_density_rad_s_sqrt_hz", gyro_noise_density_rad_s_sqrt_hz, &errors);
  RequireNonNegative("accel_noise_density_m_s2_sqrt_hz", accel_noise_density_m_s2_sqrt_hz, &errors);
  RequireNonNegative("gyro_bias_random_walk_rad_s2_sqrt_hz", gyro_bias_random_walk_rad_s2_sqrt_hz, &errors);
  RequireNonNegative("accel_bias_random_walk_m_s3_sqrt_hz", accel_bias_random_walk_m_s3_sqrt_hz, &errors);
  RequireNonNegative("gyro_bias_correlation_time_s", gyro_bias_correlation_time_s, &errors);
  RequireNonNegative("accel_bias_correlation_time_s", accel_bias_correlation_time_s, &errors);
  RequireNonNegative("gyro_turn_on_bias_std_rad_s", gyro_turn_on_bias_std_rad_s, &errors);
  RequireNonNegative("accel_turn_on_bias_std_m_s2", accel_turn_on_bias_std_m_s2, &errors);
  RequireInRange("gyro_scale_factor_error", gyro_scale_factor_error, -0.5, 0.5, &errors);
  RequireInRange("accel_scale_factor_error", accel_scale_factor_error, -0.5, 0.5, &errors);
  RequirePositive("gyro_range_rad_s", gyro_range_rad_s, &errors);
  RequirePositive("accel_range_m_s2", accel_range_m_s2, &errors);
  RequireNonNegative("gyro_resolution_rad_s", gyro_resolution_rad_s, &errors);
  RequireNonNegative("accel_resolution_m_s2", accel_resolution_m_s2, &errors);
  RequireInRange("latency_s", latency_s, 0.0, 1.0, &errors);
  return errors;
}

double SaturateAndQuantise(double value, double range, double resolution) {
  const double clamped = std::clamp(value, -range, range);
  if (resolution <= 0.0) return clamped;
  return std::round(clamped / resolution) * resolution;
}

Imu::Imu(const ImuConfig& config, RandomStream noise)
    : config_(config),
      noise_(noise),
      bias_noise_(DeriveStream(noise, "bias")),
      clock_(config.rate_hz),
      gyro_sigma_(config.gyro_noise_density_rad_s_sqrt_hz * std::sqrt(config.rate_hz)),
      accel_sigma_(config.accel_noise_density_m_s2_sqrt_hz * std::sqrt(config.rate_hz)) {
  const double dt = 1.0 / config.rate_hz;
  for (int axis = 0; axis < 3; ++axis) {
    gyro_bias_[axis] = GaussMarkov::FromRandomWalk(config.gyro_bias_random_walk_rad_s2_sqrt_hz,
                                                   config.gyro_bias_correlation_time_s, dt);
    accel_bias_[axis] = GaussMarkov::FromRandomWalk(config.accel_bias_random_walk_m_s3_sqrt_hz,
                                                    config.accel_bias_correlation_time_s, dt);
  }
  bias_processes_on_ =
      config.gyro_bias_random_walk_rad_s2_sqrt_hz > 0.0 || config.accel_bias_random_walk_m_s3_sqrt_hz > 0.0;
  RandomStream turn_on = DeriveStream(noise, "turn_on_bias");
  for (int axis = 0; axis < 3; ++axis) {
    gyro_turn_on_bias_[axis] = turn_on.Normal(0.0, config.gyro_turn_on_bias_std_rad_s);
    accel_turn_on_bias_[axis] = turn_on.Normal(0.0, config.accel_turn_on_bias_std_m_s2);
  }
}

Eigen::Vector3d Imu::gyro_bias_rad_s() const {
  return gyro_turn_on_bias_ + Eigen::Vector3d(gyro_bias_[0].value(), gyro_bias_[1].value(), gyro_bias_[2].value());
}

Eigen::Vector3d Imu::accel_bias_m_s2() const {
  return accel_turn_on_bias_ + Eigen::Vector3d(accel_bias_[0].value(), accel_bias_[1].value(), accel_bias_[2].value());
}

ImuSample Imu::Measure(double time_s, const Eigen::Vector3d& angular_velocity_rad_s,
                       const Eigen::Vector3d& specific_force_m_s2) {
  if (bias_processes_on_) {
    for (int axis = 0; axis < 3; ++axis) {
      gyro_bias_[axis].Advance(bias_noise_.Normal());
      accel_bias_[axis].Advance(bias_noise_.Normal());
    }
  }
  ImuSample sample;
  sample.time_s = time_s;
  const double gyro_scale = 1.0 + config_.gyro_scale_factor_error;
  const double accel_scale = 1.0 + config_.accel_scale_factor_error;
  // Draw order gyro x, accel x, gyro y, ... (as the white-noise-only model did).
  for (int axis = 0; axis < 3; ++axis) {
    const double gyro = gyro_scale * angular_velocity_rad_s[axis] + gyro_turn_on_bias_[axis] +
                        gyro_bias_[axis].value() + noise_.Normal(0.0, gyro_sigma_);
    const double accel = accel_scale * specific_force_m_s2[axis] + accel_turn_on_bias_[axis] +
                         accel_bias_[axis].value() + noise_.Normal(0.0, accel_sigma_);
    sample.angular_velocity_rad_s[axis] =
        SaturateAndQuantise(gyro, config_.gyro_range_rad_s, config_.gyro_resolution_rad_s);
    sample.specific_force_m_s2[axis] =
        SaturateAndQuantise(accel, config_.accel_range_m_s2, config_.accel_resolution_m_s2);
  }
  return sample;
}

ImuSample Imu::Sample(const VehicleModel& model, const VehicleState& state, const Eigen::Vector3d& acceleration_m_s2) {
  return Measure(state.time_s, state.angular_velocity_rad_s, SpecificForceBody(model, state, acceleration_m_s2));
}

}  // namespace ridgeline::vehicle
