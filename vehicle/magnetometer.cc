#include "vehicle/magnetometer.h"

#include <cmath>
#include <string>

namespace ridgeline::vehicle {

FieldErrors MagnetometerConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireNonNegative("noise_density_gauss_sqrt_hz", noise_density_gauss_sqrt_hz, &errors);
  for (int axis = 0; axis < 3; ++axis) {
    RequireInRange("earth_field_world_gauss/" + std::to_string(axis), earth_field_world_gauss[axis], -2.0, 2.0,
                   &errors);
    RequireInRange("hard_iron_offset_body_gauss/" + std::to_string(axis), hard_iron_offset_body_gauss[axis], -10.0,
                   10.0, &errors);
  }
  RequireInRange("latency_s", latency_s, 0.0, 1.0, &errors);
  return errors;
}

Magnetometer::Magnetometer(const MagnetometerConfig& config, RandomStream noise)
    : config_(config),
      noise_(noise),
      clock_(config.rate_hz),
      sigma_gauss_(config.noise_density_gauss_sqrt_hz * std::sqrt(config.rate_hz)),
      field_world_(config.earth_field_world_gauss[0], config.earth_field_world_gauss[1],
                   config.earth_field_world_gauss[2]),
      hard_iron_(config.hard_iron_offset_body_gauss[0], config.hard_iron_offset_body_gauss[1],
                 config.hard_iron_offset_body_gauss[2]) {}

MagnetometerSample Magnetometer::Sample(const VehicleState& state) {
  MagnetometerSample sample;
  sample.time_s = state.time_s;
  sample.field_body_gauss = state.attitude.conjugate() * field_world_ + hard_iron_;
  for (int axis = 0; axis < 3; ++axis) sample.field_body_gauss[axis] += noise_.Normal(0.0, sigma_gauss_);
  return sample;
}

}  // namespace ridgeline::vehicle
