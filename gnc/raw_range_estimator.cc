#include "gnc/raw_range_estimator.h"

#include <cmath>
#include <numbers>

namespace ridgeline::gnc {

FieldErrors RawRangeConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("velocity_filter_cutoff_hz", velocity_filter_cutoff_hz, &errors);
  RequirePositive("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz, &errors);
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
  const double height = range.range_m * cos_tilt;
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
