#include "vehicle/barometer.h"

namespace ridgeline::vehicle {

FieldErrors BarometerConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireNonNegative("noise_std_m", noise_std_m, &errors);
  return errors;
}

Barometer::Barometer(const BarometerConfig& config, RandomStream noise)
    : config_(config), noise_(noise), clock_(config.rate_hz) {}

BarometerSample Barometer::Sample(const VehicleState& state) {
  return {state.time_s, state.position_m.z() + noise_.Normal(0.0, config_.noise_std_m)};
}

}  // namespace ridgeline::vehicle
