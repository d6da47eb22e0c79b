#include "cli/tuning_json.h"

#include <cmath>

namespace ridgeline::cli {

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json GainsJson(const gnc::PidGains& gains) {
  return {{"kp", gains.kp}, {"ti_s", gains.ti_s}, {"td_s", gains.td_s}};
}

nlohmann::json StepMetricsJson(const gnc::StepResponseMetrics& metrics) {
  return {{"overshoot_percent", NumberOrNull(metrics.overshoot_percent)},
          {"peak_time_s", NumberOrNull(metrics.peak_time_s)},
          {"rise_time_10_90_s", NumberOrNull(metrics.rise_time_10_90_s)},
          {"rise_time_0_100_s", NumberOrNull(metrics.rise_time_0_100_s)},
          {"settling_time_2_percent_s", NumberOrNull(metrics.settling_time_2_percent_s)},
          {"settling_time_5_percent_s", NumberOrNull(metrics.settling_time_5_percent_s)},
          {"final_value", NumberOrNull(metrics.final_value)}};
}

nlohmann::json PolesJson(const std::vector<std::complex<double>>& poles) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& pole : poles) list.push_back({pole.real(), pole.imag()});
  return list;
}

}  // namespace ridgeline::cli
