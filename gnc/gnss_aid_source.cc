#include "gnc/gnss_aid_source.h"

#include <algorithm>

namespace ridgeline::gnc {

FieldErrors GnssAidConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("gnss_gate_sigma", gnss_gate_sigma, &errors);
  return errors;
}

void GnssAidSource::Control(const vehicle::GnssSample& sample, NavigationFilterCore* core,
                            AidSourceStatus* status) const {
  if (!sample.valid) return;
  // Reference state at the time of validity, less the corrections made since
  // it was stored (added back as each component fuses).
  Eigen::Vector3d stored_position = core->position_m() - core->position_correction_m();
  Eigen::Vector3d stored_velocity = core->velocity_m_s() - core->velocity_correction_m_s();
  double delay = 0.0;
  if (config_.gnss_latency_compensation) {
    if (!core->StateAt(sample.measured_at_s, &stored_position, &stored_velocity)) {
      status->rejected = true;  // older than the history
      ++status->rejected_count;
      return;
    }
    delay = std::max(0.0, core->time_s() - sample.measured_at_s);
  }
  if (!core->horizontal_aided()) {
    Reset(sample, stored_position, stored_velocity, core);
    status->rejected = false;
    ++status->fused_count;
    return;
  }
  AidSourceStatus component;
  AidSourceStatus worst;
  worst.test_ratio = -1.0;
  bool all_fused = true;
  const auto fuse = [&](const ScalarObservation& observation) {
    component = AidSourceStatus{};
    all_fused = Fuse(observation, core, &component) && all_fused;
    if (component.test_ratio > worst.test_ratio) worst = component;
  };
  for (int axis = 0; axis < 2; ++axis) fuse(UpdatePosition(sample, axis, stored_position, delay, *core));
  for (int axis = 0; axis < 3; ++axis) fuse(UpdateVelocity(sample, axis, stored_velocity, *core));
  status->innovation = worst.innovation;
  status->innovation_variance = worst.innovation_variance;
  status->test_ratio = worst.test_ratio;
  status->rejected = !all_fused;
  ++(all_fused ? status->fused_count : status->rejected_count);
}

ScalarObservation GnssAidSource::UpdatePosition(const vehicle::GnssSample& sample, int axis,
                                                const Eigen::Vector3d& stored_position_m, double delay_s,
                                                const NavigationFilterCore& core) {
  const NavigationFilterCore::Matrix& cov = core.covariance();
  const int p = NavigationFilterCore::kPosition + axis, v = NavigationFilterCore::kVelocity + axis;
  const double predicted = stored_position_m[axis] + core.position_correction_m()[axis];
  ScalarObservation observation;
  observation.ph = cov.col(p) - delay_s * cov.col(v);
  observation.hph = cov(p, p) - 2.0 * delay_s * cov(p, v) + delay_s * delay_s * cov(v, v);
  observation.innovation = sample.position_m[axis] - predicted;
  observation.variance = sample.horizontal_accuracy_m * sample.horizontal_accuracy_m;
  return observation;
}

ScalarObservation GnssAidSource::UpdateVelocity(const vehicle::GnssSample& sample, int axis,
                                                const Eigen::Vector3d& stored_velocity_m_s,
                                                const NavigationFilterCore& core) {
  const int v = NavigationFilterCore::kVelocity + axis;
  const double predicted = stored_velocity_m_s[axis] + core.velocity_correction_m_s()[axis];
  ScalarObservation observation;
  observation.ph = core.covariance().col(v);
  observation.hph = core.covariance()(v, v);
  observation.innovation = sample.velocity_m_s[axis] - predicted;
  observation.variance = sample.speed_accuracy_m_s * sample.speed_accuracy_m_s;
  return observation;
}

bool GnssAidSource::Fuse(const ScalarObservation& observation, NavigationFilterCore* core,
                         AidSourceStatus* status) const {
  return core->FuseScalar(observation.ph, observation.hph, observation.innovation, observation.variance,
                          config_.gnss_gate_sigma, status);
}

void GnssAidSource::Reset(const vehicle::GnssSample& sample, const Eigen::Vector3d& stored_position_m,
                          const Eigen::Vector3d& stored_velocity_m_s, NavigationFilterCore* core) {
  using Core = NavigationFilterCore;
  Core::Matrix& p = core->mutable_covariance();
  Eigen::Vector3d& position = core->mutable_position_m();
  Eigen::Vector3d& velocity = core->mutable_velocity_m_s();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d then_position = stored_position_m + core->position_correction_m();
    const Eigen::Vector3d then_velocity = stored_velocity_m_s + core->velocity_correction_m_s();
    velocity[axis] = sample.velocity_m_s[axis] + (velocity[axis] - then_velocity[axis]);
    p.row(Core::kVelocity + axis).setZero();
    p.col(Core::kVelocity + axis).setZero();
    p(Core::kVelocity + axis, Core::kVelocity + axis) = sample.speed_accuracy_m_s * sample.speed_accuracy_m_s;
    if (axis < 2) {
      position[axis] = sample.position_m[axis] + (position[axis] - then_position[axis]);
      p.row(Core::kPosition + axis).setZero();
      p.col(Core::kPosition + axis).setZero();
      p(Core::kPosition + axis, Core::kPosition + axis) = sample.horizontal_accuracy_m * sample.horizontal_accuracy_m;
    }
  }
  core->set_horizontal_aided();
}

}  // namespace ridgeline::gnc
