#include "vehicle/barometer.h"

#include <algorithm>
#include <limits>

namespace ridgeline::vehicle {

FieldErrors BarometerConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireNonNegative("noise_std_m", noise_std_m, &errors);
  RequireNonNegative("drift_std_m", drift_std_m, &errors);
  RequirePositive("drift_time_constant_s", drift_time_constant_s, &errors);
  RequirePositive("ground_effect_height_m", ground_effect_height_m, &errors);
  RequireInRange("ground_effect_error_m", ground_effect_error_m, -20.0, 20.0, &errors);
  RequireInRange("latency_s", latency_s, 0.0, 1.0, &errors);
  return errors;
}

Barometer::Barometer(const BarometerConfig& config, RandomStream noise)
    : config_(config), noise_(noise), drift_noise_(DeriveStream(noise, "drift")), clock_(config.rate_hz) {
  if (config.drift_std_m > 0.0) {
    drift_ = GaussMarkov::FromStationary(config.drift_std_m, config.drift_time_constant_s, 1.0 / config.rate_hz);
    drift_.set_value(drift_noise_.Normal(0.0, config.drift_std_m));  // start in the stationary distribution
  }
}

BarometerSample Barometer::Sample(const VehicleState& state) {
  return Sample(state, std::numeric_limits<double>::infinity());
}

BarometerSample Barometer::Sample(const VehicleState& state, double height_above_ground_m) {
  double altitude = state.position_m.z() + noise_.Normal(0.0, config_.noise_std_m);
  if (config_.drift_std_m > 0.0) altitude += drift_.Advance(drift_noise_.Normal());
  if (height_above_ground_m < config_.ground_effect_height_m) {
    const double depth = 1.0 - std::max(height_above_ground_m, 0.0) / config_.ground_effect_height_m;
    altitude += config_.ground_effect_error_m * depth;
  }
  return {state.time_s, altitude};
}

}  // namespace ridgeline::vehicle
