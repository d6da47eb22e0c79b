#include "vehicle/sensor_fault.h"

namespace ridgeline::vehicle {

FieldErrors FaultSchedule::Validate(double sample_rate_hz) const {
  FieldErrors errors;
  RequireInRange("rate_per_s", rate_per_s, 0.0, sample_rate_hz, &errors);
  RequireNonNegative("duration_s", duration_s, &errors);
  RequireWithinLimit("windows_s", "gives windows:", static_cast<double>(windows_s.size()), limits::kMaxFaultWindows,
                     "kMaxFaultWindows", &errors);
  if (windows_s.size() > static_cast<std::size_t>(limits::kMaxFaultWindows)) return errors;
  for (std::size_t i = 0; i < windows_s.size(); ++i) {
    const std::string path = "windows_s/" + std::to_string(i);
    RequireNonNegative(path + "/0", windows_s[i][0], &errors);
    RequireFinite(path + "/1", windows_s[i][1], &errors);
    if (windows_s[i][1] < windows_s[i][0]) {
      errors.push_back({path + "/1", "expected an end no earlier than the start (" + FormatValue(windows_s[i][0]) +
                                         "), found " + FormatValue(windows_s[i][1])});
    }
  }
  return errors;
}

FaultProcess::FaultProcess(const FaultSchedule& schedule, double sample_rate_hz, RandomStream stream)
    : schedule_(schedule), onset_probability_(schedule.rate_per_s / sample_rate_hz), stream_(stream) {}

bool FaultProcess::Active(double time_s, bool* onset) {
  if (onset != nullptr) *onset = false;
  if (!schedule_.Enabled()) return false;
  const double draw = stream_.Uniform();
  for (const std::array<double, 2>& window : schedule_.windows_s) {
    if (time_s >= window[0] && time_s <= window[1]) return true;
  }
  if (time_s < episode_end_s_) return true;
  if (draw < onset_probability_) {
    episode_end_s_ = time_s + schedule_.duration_s;
    if (onset != nullptr) *onset = true;
    return true;
  }
  return false;
}

}  // namespace ridgeline::vehicle
