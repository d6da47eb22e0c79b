#pragma once
/// @file
/// JSON forms of tuning and step-response results printed by `ridgeline tune`
/// and `ridgeline paper`.

#include <complex>
#include <nlohmann/json.hpp>
#include <vector>

#include "gnc/height_loop_analysis.h"
#include "gnc/pid_controller.h"

namespace ridgeline::cli {

/// `value`, or null when it is not finite (JSON has no NaN or infinity).
nlohmann::json NumberOrNull(double value);
/// {"kp", "ti_s", "td_s"} of `gains`.
nlohmann::json GainsJson(const gnc::PidGains& gains);
/// Overshoot, peak, rise, settling times and final value of a step response (null when not reached).
nlohmann::json StepMetricsJson(const gnc::StepResponseMetrics& metrics);
/// Poles as [real, imaginary] pairs.
nlohmann::json PolesJson(const std::vector<std::complex<double>>& poles);

}  // namespace ridgeline::cli
