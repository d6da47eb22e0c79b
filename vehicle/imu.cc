#include "vehicle/imu.h"

#include <cmath>

namespace ridgeline::vehicle {

FieldErrors ImuConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireNonNegative("gyro_noise_density_rad_s_sqrt_hz", gyro_noise_density_rad_s_sqrt_hz, &errors);
  RequireNonNegative("accel_noise_density_m_s2_sqrt_hz", accel_noise_density_m_s2_sqrt_hz, &errors);
  return errors;
}

Imu::Imu(const ImuConfig& config, RandomStream noise)
    : config_(config),
      noise_(noise),
      clock_(config.rate_hz),
      gyro_sigma_(config.gyro_noise_density_rad_s_sqrt_hz * std::sqrt(config.rate_hz)),
      accel_sigma_(config.accel_noise_density_m_s2_sqrt_hz * std::sqrt(config.rate_hz)) {}

ImuSample Imu::Sample(const VehicleModel& model, const VehicleState& state,
                      const VehicleStateDerivative& derivative) {
  ImuSample sample;
  sample.time_s = state.time_s;
  sample.angular_velocity_rad_s = state.angular_velocity_rad_s;
  sample.specific_force_m_s2 = SpecificForceBody(model, state, derivative);
  for (int axis = 0; axis < 3; ++axis) {
    sample.angular_velocity_rad_s[axis] += noise_.Normal(0.0, gyro_sigma_);
    sample.specific_force_m_s2[axis] += noise_.Normal(0.0, accel_sigma_);
  }
  return sample;
}

}  // namespace ridgeline::vehicle
