#include "gnc/range_aid_source.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace ridgeline::gnc {

FieldErrors RangeAidConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("range_noise_std_m", range_noise_std_m, &errors);
  RequireNonNegative("range_resolution_m", range_resolution_m, &errors);
  RequireNonNegative("range_scale_error", range_scale_error, &errors);
  RequirePositive("range_gate_sigma", range_gate_sigma, &errors);
  RequireNonNegative("min_range_m", min_range_m, &errors);
  RequirePositive("max_range_m", max_range_m, &errors);
  RequireInRange("max_tilt_deg", max_tilt_deg, 0.0, 89.0, &errors);
  if (terrain_reset_samples < 1) {
    errors.push_back({"terrain_reset_samples", "expected >= 1, found " + std::to_string(terrain_reset_samples)});
  }
  RequirePositive("terrain_reset_spread_m", terrain_reset_spread_m, &errors);
  RequirePositive("kinematic_gate_sigma", kinematic_gate_sigma, &errors);
  if (stuck_samples < 2) {
    errors.push_back({"stuck_samples", "expected >= 2, found " + std::to_string(stuck_samples)});
  }
  RequirePositive("stuck_motion_m", stuck_motion_m, &errors);
  RequireInRange("kinematic_recovery_time_s", kinematic_recovery_time_s, 0.0, 3600.0, &errors);
  RequireInRange("kinematic_recovery_min_speed_m_s", kinematic_recovery_min_speed_m_s, 0.0, 100.0, &errors);
  return errors;
}

RangeAidSource::RangeAidSource(const RangeAidConfig& config)
    : config_(config), min_cos_tilt_(std::cos(config.max_tilt_deg * std::numbers::pi / 180.0)) {}

double RangeAidSource::MeasurementVariance(double range_m) const {
  return config_.range_noise_std_m * config_.range_noise_std_m +
         config_.range_resolution_m * config_.range_resolution_m / 12.0 +
         std::pow(config_.range_scale_error * range_m, 2);
}

void RangeAidSource::Reject(AidSourceStatus* status) {
  status->rejected = true;
  ++status->rejected_count;
  has_previous_range_ = false;
}

bool RangeAidSource::Usable(const vehicle::RangeSample& range, double cos_tilt, const NavigationFilterCore& core,
                            EstimatorStatus* status) {
  if (!range.valid || range.range_m < config_.min_range_m || range.range_m >= config_.max_range_m ||
      cos_tilt < min_cos_tilt_) {
    unchanged_count_ = 0;
    Reject(&status->range);
    return false;
  }
  // Stuck: unchanged within the resolution for stuck_samples readings while
  // the vehicle moved vertically (a frozen output; its readings agree with
  // each other and must not be taken as a terrain step).
  if (unchanged_count_ > 0 && std::abs(range.range_m - unchanged_range_m_) <= 0.5 * config_.range_resolution_m + 1e-9) {
    ++unchanged_count_;
  } else {
    unchanged_count_ = 1;
    unchanged_range_m_ = range.range_m;
    unchanged_altitude_m_ = core.position_m().z();
  }
  if (unchanged_count_ >= config_.stuck_samples &&
      std::abs(core.position_m().z() - unchanged_altitude_m_) > config_.stuck_motion_m) {
    ++status->range_stuck_rejections;
    pending_rejections_ = 0;
    Reject(&status->range);
    return false;
  }
  return true;
}

void RangeAidSource::CheckKinematics(double time_s, double height_m, double r, const NavigationFilterCore& core,
                                     EstimatorStatus* status) {
  // Range rate against the vertical velocity.
  if (has_previous_range_ && time_s > previous_range_time_s_) {
    const double dt = time_s - previous_range_time_s_;
    const double rate_innovation = (height_m - previous_height_m_) / dt - core.velocity_m_s().z();
    const double variance =
        2.0 * r / (dt * dt) + core.covariance()(NavigationFilterCore::kVz, NavigationFilterCore::kVz);
    const double ratio = std::min(10.0, rate_innovation * rate_innovation /
                                            (config_.kinematic_gate_sigma * config_.kinematic_gate_sigma * variance));
    status->range_kinematic_test_ratio += (1.0 - std::exp(-dt / 1.0)) * (ratio - status->range_kinematic_test_ratio);
    if (config_.kinematic_consistency_gating) {
      if (status->range_kinematic_test_ratio >= 1.0) {
        if (status->range_kinematically_consistent) ++status->range_inconsistent_onsets;
        status->range_kinematically_consistent = false;
        last_inconsistent_s_ = time_s;
      } else if (!status->range_kinematically_consistent && ratio < 1.0 &&
                 (config_.kinematic_recovery_min_speed_m_s <= 0.0 ||
                  std::abs(core.velocity_m_s().z()) > config_.kinematic_recovery_min_speed_m_s) &&
                 time_s - last_inconsistent_s_ > config_.kinematic_recovery_time_s) {
        status->range_kinematically_consistent = true;
      }
    }
  }
  has_previous_range_ = true;
  previous_height_m_ = height_m;
  previous_range_time_s_ = time_s;
}

void RangeAidSource::Control(const vehicle::RangeSample& range, double cos_tilt, NavigationFilterCore* core,
                             EstimatorStatus* status) {
  if (!Usable(range, cos_tilt, *core, status)) return;
  const double height = range.range_m * cos_tilt;
  const double r = MeasurementVariance(range.range_m);
  CheckKinematics(range.time_s, height, r, *core, status);
  if (!status->range_kinematically_consistent) {
    ++status->range_inconsistent_rejections;
    pending_rejections_ = 0;
    status->range.rejected = true;
    ++status->range.rejected_count;
    return;
  }
  if (!core->terrain_initialised()) {
    Reset(height, r, core);
    ++status->range.fused_count;
    return;
  }
  if (Fuse(Update(height, cos_tilt, r, *core), core, &status->range)) {
    pending_rejections_ = 0;
    return;
  }
  // Consecutive agreeing rejections are a terrain step.
  if (pending_rejections_ == 0 ||
      std::max(pending_max_m_, height) - std::min(pending_min_m_, height) > config_.terrain_reset_spread_m) {
    pending_rejections_ = 0;
    pending_min_m_ = pending_max_m_ = height;
  }
  ++pending_rejections_;
  pending_min_m_ = std::min(pending_min_m_, height);
  pending_max_m_ = std::max(pending_max_m_, height);
  if (pending_rejections_ >= config_.terrain_reset_samples) {
    Reset(height, r, core);
    ++status->terrain_resets;
    pending_rejections_ = 0;
  }
}

ScalarObservation RangeAidSource::Update(double height_m, double cos_tilt, double r, const NavigationFilterCore& core) {
  // h = range cos(tilt) = z - t over flat ground; a tilt error dtheta moves
  // cos(tilt) by dtheta . (b x e_z) (b = body z in the world), so
  // H = dp_z - dt - (h / cos_tilt) (b_y, -b_x, 0) . dtheta, with the
  // predicted h (the measured one would correlate H with the innovation and
  // bias the tilt).
  using Core = NavigationFilterCore;
  const Core::Matrix& p = core.covariance();
  const Eigen::Matrix3d& rotation = core.rotation();
  const double lever = std::max(0.0, core.position_m().z() - core.terrain_m()) / cos_tilt;
  const double hx = -lever * rotation(1, 2), hy = lever * rotation(0, 2);
  ScalarObservation observation;
  observation.ph =
      p.col(Core::kZ) - p.col(Core::kTerrain) + hx * p.col(Core::kAttitude) + hy * p.col(Core::kAttitude + 1);
  const Core::Vector& ph = observation.ph;
  observation.hph = ph[Core::kZ] - ph[Core::kTerrain] + hx * ph[Core::kAttitude] + hy * ph[Core::kAttitude + 1];
  observation.innovation = height_m - (core.position_m().z() - core.terrain_m());
  observation.variance = r;
  return observation;
}

bool RangeAidSource::Fuse(const ScalarObservation& observation, NavigationFilterCore* core,
                          AidSourceStatus* status) const {
  return core->FuseScalar(observation.ph, observation.hph, observation.innovation, observation.variance,
                          config_.range_gate_sigma, status);
}

void RangeAidSource::Reset(double height_m, double r, NavigationFilterCore* core) {
  using Core = NavigationFilterCore;
  Core::Matrix& p = core->mutable_covariance();
  core->mutable_terrain_m() = core->position_m().z() - height_m;
  p.row(Core::kTerrain) = p.row(Core::kZ);
  p.col(Core::kTerrain) = p.col(Core::kZ);
  p(Core::kTerrain, Core::kTerrain) = p(Core::kZ, Core::kZ) + r;
  core->set_terrain_initialised();
}

}  // namespace ridgeline::gnc
