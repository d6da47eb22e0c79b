#include "gnc/raw_range_estimator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace ridgeline::gnc {

FieldErrors RawRangeConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("velocity_filter_cutoff_hz", velocity_filter_cutoff_hz, &errors);
  RequirePositive("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz, &errors);
  RequireInRange("glitch_threshold_m", glitch_threshold_m, 0.0, 1000.0, &errors);
  if (glitch_samples < 1 || glitch_samples > 1000) {
    errors.push_back({"glitch_samples", "expected an integer in [1, 1000], found " + std::to_string(glitch_samples)});
  }
  return errors;
}

RawRangeEstimator::RawRangeEstimator(const RawRangeConfig& config) : config_(config) {}

void RawRangeEstimator::FuseRange(const vehicle::RangeSample& range, double cos_tilt) {
  if (!range.valid || cos_tilt <= 0.0) {
    ++status_.range.rejected_count;
    status_.range.rejected = true;
    estimate_.vertical_velocity_m_s = 0.0;
    has_previous_ = false;
    return;
  }
  const double reading = range.range_m * cos_tilt;
  if (config_.glitch_threshold_m > 0.0) {
    const double jump = reading - reference_height_m_;
    if (has_reference_ && std::abs(jump) >= config_.glitch_threshold_m) {
      glitch_count_ = jump > 0.0 ? std::max(glitch_count_, 0) + 1 : std::min(glitch_count_, 0) - 1;
      if (std::abs(glitch_count_) < config_.glitch_samples) {
        ++status_.range.rejected_count;
        status_.range.rejected = true;
        return;
      }
      surface_offset_m_ = estimate_.height_above_ground_m - reading;
      ++status_.terrain_resets;
    }
    glitch_count_ = 0;
    has_reference_ = true;
    reference_height_m_ = reading;
  }
  const double height = reading + surface_offset_m_;
  if (has_previous_ && range.time_s > previous_time_s_) {
    const double dt = range.time_s - previous_time_s_;
    const double velocity_alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.velocity_filter_cutoff_hz * dt);
    const double previous_velocity = estimate_.vertical_velocity_m_s;
    estimate_.vertical_velocity_m_s += velocity_alpha * ((height - previous_height_m_) / dt - previous_velocity);
    const double acceleration_alpha =
        1.0 - std::exp(-2.0 * std::numbers::pi * config_.acceleration_filter_cutoff_hz * dt);
    estimate_.vertical_acceleration_m_s2 +=
        acceleration_alpha *
        ((estimate_.vertical_velocity_m_s - previous_velocity) / dt - estimate_.vertical_acceleration_m_s2);
  }
  status_.range.innovation = height - estimate_.height_above_ground_m;
  status_.range.rejected = false;
  ++status_.range.fused_count;
  estimate_.height_above_ground_m = height;
  estimate_.height_valid = true;
  has_previous_ = true;
  previous_height_m_ = height;
  previous_time_s_ = range.time_s;
}

}  // namespace ridgeline::gnc
