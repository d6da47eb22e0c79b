#include "vehicle/gnss.h"

#include <cmath>
#include <string>

namespace ridgeline::vehicle {

FieldErrors GnssConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_hz", rate_hz, 1e-3, physics_rate_hz, &errors);
  RequireInRange("latency_s", latency_s, 0.0, 2.0, &errors);
  RequireNonNegative("horizontal_noise_std_m", horizontal_noise_std_m, &errors);
  RequireNonNegative("vertical_noise_std_m", vertical_noise_std_m, &errors);
  RequireNonNegative("horizontal_bias_std_m", horizontal_bias_std_m, &errors);
  RequireNonNegative("vertical_bias_std_m", vertical_bias_std_m, &errors);
  RequirePositive("bias_correlation_time_s", bias_correlation_time_s, &errors);
  RequireNonNegative("velocity_noise_std_m_s", velocity_noise_std_m_s, &errors);
  for (std::size_t i = 0; i < outage_windows_s.size(); ++i) {
    const std::string path = "outage_windows_s/" + std::to_string(i);
    RequireNonNegative(path + "/0", outage_windows_s[i][0], &errors);
    RequireFinite(path + "/1", outage_windows_s[i][1], &errors);
    if (outage_windows_s[i][1] < outage_windows_s[i][0]) {
      errors.push_back({path + "/1", "expected an end no earlier than the start (" +
                                         FormatValue(outage_windows_s[i][0]) + "), found " +
                                         FormatValue(outage_windows_s[i][1])});
    }
  }
  RequireInRange("outage_rate_per_s", outage_rate_per_s, 0.0, rate_hz, &errors);
  RequireNonNegative("outage_duration_s", outage_duration_s, &errors);
  return errors;
}

Gnss::Gnss(const GnssConfig& config, RandomStream noise)
    : config_(config),
      noise_(noise),
      bias_noise_(DeriveStream(noise, "bias")),
      outage_noise_(DeriveStream(noise, "outage")),
      clock_(config.rate_hz) {
  const double dt = 1.0 / config.rate_hz;
  const double sigma[3] = {config.horizontal_bias_std_m, config.horizontal_bias_std_m, config.vertical_bias_std_m};
  for (int axis = 0; axis < 3; ++axis) {
    bias_[axis] = GaussMarkov::FromStationary(sigma[axis], config.bias_correlation_time_s, dt);
    bias_[axis].set_value(bias_noise_.Normal(0.0, sigma[axis]));  // stationary from the start
  }
}

bool Gnss::InOutage(double time_s) {
  // One draw per fix whatever the state, so the stream's position depends only on time.
  const double draw = outage_noise_.Uniform();
  for (const std::array<double, 2>& window : config_.outage_windows_s) {
    if (time_s >= window[0] && time_s <= window[1]) return true;
  }
  if (time_s < random_outage_end_s_) return true;
  if (draw < config_.outage_rate_per_s / config_.rate_hz) {
    random_outage_end_s_ = time_s + config_.outage_duration_s;
    return true;
  }
  return false;
}

GnssSample Gnss::Measure(const VehicleState& state) {
  GnssSample sample;
  sample.measured_at_s = state.time_s;
  sample.time_s = state.time_s + config_.latency_s;
  const double white[3] = {config_.horizontal_noise_std_m, config_.horizontal_noise_std_m,
                           config_.vertical_noise_std_m};
  for (int axis = 0; axis < 3; ++axis) {
    const double bias = bias_[axis].Advance(bias_noise_.Normal());
    sample.position_m[axis] = state.position_m[axis] + bias + noise_.Normal(0.0, white[axis]);
    sample.velocity_m_s[axis] = state.velocity_m_s[axis] + noise_.Normal(0.0, config_.velocity_noise_std_m_s);
  }
  sample.valid = !InOutage(state.time_s);
  sample.horizontal_accuracy_m = std::hypot(config_.horizontal_noise_std_m, config_.horizontal_bias_std_m);
  sample.vertical_accuracy_m = std::hypot(config_.vertical_noise_std_m, config_.vertical_bias_std_m);
  sample.speed_accuracy_m_s = config_.velocity_noise_std_m_s;
  return sample;
}

}  // namespace ridgeline::vehicle
