#include "vehicle/rangefinder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vehicle/gauss_markov.h"

namespace ridgeline::vehicle {

FieldErrors RangefinderConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireNonNegative("noise_std_m", noise_std_m, &errors);
  RequireNonNegative("resolution_m", resolution_m, &errors);
  RequireNonNegative("min_range_m", min_range_m, &errors);
  RequirePositive("max_range_m", max_range_m, &errors);
  if (errors.empty() && max_range_m <= min_range_m) {
    errors.push_back({"max_range_m", "expected more than min_range_m (" + FormatValue(min_range_m) + "), found " +
                                         FormatValue(max_range_m)});
  }
  for (int axis = 0; axis < 3; ++axis) {
    RequireFinite("mount_position_body_m/" + std::to_string(axis), mount_position_body_m[axis], &errors);
  }
  RequireInRange("latency_s", latency_s, 0.0, 1.0, &errors);
  RequireNonNegative("noise_std_per_m", noise_std_per_m, &errors);
  RequireInRange("beam_divergence_rad", beam_divergence_rad, 0.0, 0.5, &errors);
  if (beam_ring_rays < 0) {
    errors.push_back({"beam_ring_rays", "expected an integer >= 0, found " + std::to_string(beam_ring_rays)});
  }
  RequireWithinLimit("beam_ring_rays", "rays per sample on the cone:", beam_ring_rays, limits::kMaxRingRays,
                     "kMaxRingRays", &errors);
  RequireInRange("mount_pitch_deg", mount_pitch_deg, -90.0, 90.0, &errors);
  if (out_of_range_report != "invalid" && out_of_range_report != "zero" && out_of_range_report != "max" &&
      out_of_range_report != "alias") {
    errors.push_back({"out_of_range_report", "expected one of \"invalid\", \"zero\", \"max\", \"alias\", found \"" +
                                                 out_of_range_report + "\""});
  }
  if (spurious_max_m != 0.0 &&
      (!std::isfinite(spurious_max_m) || spurious_max_m <= min_range_m || spurious_max_m > max_range_m)) {
    errors.push_back({"spurious_max_m", "expected 0 (= max_range_m) or a range in (min_range_m, max_range_m] (" +
                                            FormatValue(min_range_m) + ", " + FormatValue(max_range_m) + "], found " +
                                            FormatValue(spurious_max_m)});
  }
  const double rate = rate_hz > 0.0 ? rate_hz : 1.0;
  AppendNested("dropout", dropout.Validate(rate), &errors);
  AppendNested("spurious", spurious.Validate(rate), &errors);
  AppendNested("stuck", stuck.Validate(rate), &errors);
  AppendNested("offset", offset.Validate(rate), &errors);
  RequireFinite("offset_m", offset_m, &errors);
  return errors;
}

Rangefinder::Rangefinder(const RangefinderConfig& config, RandomStream noise)
    : config_(config),
      noise_(noise),
      clock_(config.rate_hz),
      mount_body_(config.mount_position_body_m[0], config.mount_position_body_m[1], config.mount_position_body_m[2]),
      dropout_(config.dropout, config.rate_hz, DeriveStream(noise, "dropout")),
      spurious_(config.spurious, config.rate_hz, DeriveStream(noise, "spurious")),
      stuck_(config.stuck, config.rate_hz, DeriveStream(noise, "stuck")),
      offset_(config.offset, config.rate_hz, DeriveStream(noise, "offset")),
      spurious_range_(DeriveStream(noise, "spurious_range")),
      surface_(DeriveStream(noise, "surface")),
      spurious_max_m_(config.spurious_max_m > 0.0 ? config.spurious_max_m : config.max_range_m) {
  const double pitch = config.mount_pitch_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d axis(std::sin(pitch), 0.0, -std::cos(pitch));
  const Eigen::Vector3d across_1(std::cos(pitch), 0.0, std::sin(pitch));
  const Eigen::Vector3d across_2(0.0, 1.0, 0.0);
  directions_body_[0] = axis;
  const int ring = std::clamp(config.beam_ring_rays, 0, kMaxRingRays);
  const double half_angle = 0.5 * config.beam_divergence_rad;
  for (int i = 0; i < ring; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / ring;
    directions_body_[static_cast<std::size_t>(i) + 1] =
        (std::cos(half_angle) * axis + std::sin(half_angle) * (std::cos(phi) * across_1 + std::sin(phi) * across_2))
            .normalized();
  }
  ray_count_ = 1 + ring;
  if (config.out_of_range_report == "zero") out_of_range_ = OutOfRange::kZero;
  if (config.out_of_range_report == "max") out_of_range_ = OutOfRange::kMax;
  if (config.out_of_range_report == "alias") out_of_range_ = OutOfRange::kAlias;
}

world::Ray Rangefinder::BeamRay(const VehicleState& state) const {
  world::Ray ray;
  ray.origin_m = state.position_m + state.attitude * mount_body_;
  ray.direction = state.attitude * directions_body_[0];
  // Search a little past the limit so noise can carry a far return either way.
  const double seen_m = out_of_range_ == OutOfRange::kAlias ? 2.0 * config_.max_range_m : config_.max_range_m;
  ray.max_range_m = seen_m + 5.0 * config_.noise_std_m + config_.resolution_m + std::abs(config_.offset_m);
  return ray;
}

RangeSample Rangefinder::Report(RangeSample sample, double beyond_max_m) {
  if (sample.valid) {
    alias_run_ = 0;
    return sample;
  }
  if (out_of_range_ == OutOfRange::kAlias) {
    sample.valid = true;
    sample.range_m = beyond_max_m > 0.0 && alias_run_ % 2 == 1 ? beyond_max_m : 0.0;
    alias_run_ = beyond_max_m > 0.0 ? alias_run_ + 1 : 0;
  } else if (out_of_range_ == OutOfRange::kZero) {
    sample.valid = true;
    sample.range_m = 0.0;
  } else if (out_of_range_ == OutOfRange::kMax) {
    sample.valid = true;
    sample.range_m = config_.max_range_m;
  } else {
    sample.range_m = 0.0;
  }
  return sample;
}

RangeSample Rangefinder::NoReturnReport() const {
  RangeSample sample;
  sample.valid = out_of_range_ != OutOfRange::kInvalid;
  sample.range_m = out_of_range_ == OutOfRange::kMax ? config_.max_range_m : 0.0;
  return sample;
}

RangeSample Rangefinder::Sample(const VehicleState& state, const world::OccupancyMap& map) {
  RangeSample sample;
  sample.time_s = state.time_s;
  ++counts_.samples;
  world::Ray ray = BeamRay(state);
  const world::WorldGeometry* surfaces =
      map.geometry() != nullptr && !map.geometry()->spec.surfaces.empty() ? map.geometry() : nullptr;
  const auto cast = [&] { return surfaces ? surface_.Apply(ray, map.CastRay(ray), surfaces) : map.CastRay(ray); };
  world::RayHit nearest = cast();
  for (int i = 1; i < ray_count_; ++i) {
    ray.direction = state.attitude * directions_body_[static_cast<std::size_t>(i)];
    const world::RayHit hit = cast();
    if (hit.hit && (!nearest.hit || hit.range_m < nearest.range_m)) nearest = hit;
  }
  // Draw every sample, hit or not, so each stream's position depends only on time.
  const double normal = noise_.Normal();
  bool onset = false;
  const bool offset_active = offset_.Active(state.time_s, &onset);
  if (onset) ++counts_.offset_onsets;
  const bool spurious_active = spurious_.Active(state.time_s);
  const double spurious_draw = spurious_range_.Uniform(config_.min_range_m, spurious_max_m_);
  const bool dropout_active = dropout_.Active(state.time_s);
  const bool stuck_active = stuck_.Active(state.time_s, &onset);
  if (onset) ++counts_.stuck_onsets;

  bool have_return = nearest.hit;
  double range = 0.0;
  if (have_return) {
    const double sigma = config_.noise_std_m + config_.noise_std_per_m * nearest.range_m;
    range = nearest.range_m + sigma * normal;
    if (offset_active) range += config_.offset_m;
  }
  if (spurious_active) {
    have_return = true;
    range = spurious_draw;
    ++counts_.spurious;
  }
  if (config_.resolution_m > 0.0) range = std::round(range / config_.resolution_m) * config_.resolution_m;
  double beyond_max_m = 0.0;
  if (have_return && range >= config_.min_range_m && range <= config_.max_range_m) {
    sample.valid = true;
    sample.range_m = range;
  } else if (have_return && range > config_.max_range_m) {
    beyond_max_m = range;
  }
  if (dropout_active) {
    sample.valid = false;
    sample.range_m = 0.0;
    beyond_max_m = 0.0;
    ++counts_.dropouts;
  }
  sample = Report(sample, beyond_max_m);
  if (stuck_active) {
    if (!was_stuck_) {
      stuck_sample_ = last_sample_;
      if (config_.stuck_at_zero) stuck_sample_ = NoReturnReport();
    }
    stuck_sample_.time_s = state.time_s;
    sample = stuck_sample_;
  }
  was_stuck_ = stuck_active;
  last_sample_ = sample;
  return sample;
}

}  // namespace ridgeline::vehicle
