#include "vehicle/rangefinder.h"

#include <cmath>

namespace ridgeline::vehicle {

FieldErrors RangefinderConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireNonNegative("noise_std_m", noise_std_m, &errors);
  RequireNonNegative("resolution_m", resolution_m, &errors);
  RequireNonNegative("min_range_m", min_range_m, &errors);
  RequirePositive("max_range_m", max_range_m, &errors);
  if (errors.empty() && max_range_m <= min_range_m) {
    errors.push_back({"max_range_m", "expected more than min_range_m (" + FormatValue(min_range_m) +
                                         "), found " + FormatValue(max_range_m)});
  }
  for (int axis = 0; axis < 3; ++axis) {
    RequireFinite("mount_position_body_m/" + std::to_string(axis), mount_position_body_m[axis], &errors);
  }
  return errors;
}

Rangefinder::Rangefinder(const RangefinderConfig& config, RandomStream noise)
    : config_(config), noise_(noise), clock_(config.rate_hz) {}

world::Ray Rangefinder::BeamRay(const VehicleState& state) const {
  const Eigen::Vector3d mount(config_.mount_position_body_m[0], config_.mount_position_body_m[1],
                              config_.mount_position_body_m[2]);
  world::Ray ray;
  ray.origin_m = state.position_m + state.attitude * mount;
  ray.direction = state.attitude * Eigen::Vector3d(0.0, 0.0, -1.0);
  // Search a little past the limit so noise can carry a far return either way.
  ray.max_range_m = config_.max_range_m + 5.0 * config_.noise_std_m + config_.resolution_m;
  return ray;
}

RangeSample Rangefinder::Sample(const VehicleState& state, const world::OccupancyMap& map) {
  RangeSample sample;
  sample.time_s = state.time_s;
  const world::RayHit hit = map.CastRay(BeamRay(state));
  // Draw every sample, hit or not, so the stream's position depends only on time.
  const double noise = noise_.Normal(0.0, config_.noise_std_m);
  if (!hit.hit) return sample;
  double range = hit.range_m + noise;
  if (config_.resolution_m > 0.0) range = std::round(range / config_.resolution_m) * config_.resolution_m;
  if (range < config_.min_range_m || range > config_.max_range_m) return sample;
  sample.valid = true;
  sample.range_m = range;
  return sample;
}

}  // namespace ridgeline::vehicle
