#include "gnc/barometer_aid_source.h"

namespace ridgeline::gnc {

FieldErrors BarometerAidConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("barometer_noise_std_m", barometer_noise_std_m, &errors);
  RequirePositive("barometer_gate_sigma", barometer_gate_sigma, &errors);
  return errors;
}

void BarometerAidSource::Control(const vehicle::BarometerSample& sample, NavigationFilterCore* core,
                                 AidSourceStatus* status) const {
  if (!core->altitude_aided()) Reset(sample, core);
  Fuse(Update(sample, *core), core, status);
}

ScalarObservation BarometerAidSource::Update(const vehicle::BarometerSample& sample,
                                             const NavigationFilterCore& core) const {
  ScalarObservation observation;
  observation.ph = core.covariance().col(NavigationFilterCore::kZ);
  observation.hph = core.covariance()(NavigationFilterCore::kZ, NavigationFilterCore::kZ);
  observation.innovation = sample.altitude_m - core.position_m().z();
  observation.variance = config_.barometer_noise_std_m * config_.barometer_noise_std_m;
  return observation;
}

bool BarometerAidSource::Fuse(const ScalarObservation& observation, NavigationFilterCore* core,
                              AidSourceStatus* status) const {
  return core->FuseScalar(observation.ph, observation.hph, observation.innovation, observation.variance,
                          config_.barometer_gate_sigma, status);
}

void BarometerAidSource::Reset(const vehicle::BarometerSample& sample, NavigationFilterCore* core) {
  // The first altitude aid is the reference (terrain moves with z).
  const double shift = sample.altitude_m - core->position_m().z();
  core->mutable_position_m().z() += shift;
  core->mutable_terrain_m() += shift;
  core->set_altitude_aided();
}

}  // namespace ridgeline::gnc
