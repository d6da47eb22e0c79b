/// @file
/// `ridgeline tune`: the paper's attenuation-curve method (Table 2) and
/// Ziegler-Nichols, automated on the linear vertical-channel model.

#include <charconv>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "campaigns/cli/command_line.h"
#include "campaigns/cli/commands.h"
#include "gnc/height_loop_analysis.h"

namespace ridgeline::cli {
namespace {

double NumberOption(const CommandLine& line, const std::string& name, double fallback) {
  const auto text = line.Value(name);
  if (!text) return fallback;
  double value = 0.0;
  const auto result = std::from_chars(text->data(), text->data() + text->size(), value);
  if (result.ec != std::errc() || result.ptr != text->data() + text->size() || !std::isfinite(value)) {
    throw UsageError("--" + name + " expects a number, found \"" + *text + "\"");
  }
  return value;
}

nlohmann::json GainsJson(const gnc::PidGains& gains) {
  return {{"kp", gains.kp}, {"ti_s", gains.ti_s}, {"td_s", gains.td_s}};
}

nlohmann::json NumberOrNull(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json StepMetricsJson(const gnc::StepResponseMetrics& m) {
  return {{"overshoot_percent", NumberOrNull(m.overshoot_percent)},
          {"peak_time_s", NumberOrNull(m.peak_time_s)},
          {"rise_time_10_90_s", NumberOrNull(m.rise_time_10_90_s)},
          {"rise_time_0_100_s", NumberOrNull(m.rise_time_0_100_s)},
          {"settling_time_2_percent_s", NumberOrNull(m.settling_time_2_percent_s)},
          {"settling_time_5_percent_s", NumberOrNull(m.settling_time_5_percent_s)},
          {"final_value", NumberOrNull(m.final_value)}};
}

nlohmann::json PolesJson(const std::vector<std::complex<double>>& poles) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& pole : poles) list.push_back({pole.real(), pole.imag()});
  return list;
}

int TuneCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments,
                         {"method", "loop", "controller", "decay-ratio", "time-base", "derivative",
                          "inner-kp", "inner-ti-s", "inner-td-s", "thrust-gain-n", "mass-kg",
                          "motor-time-constant-s"},
                         {});
  if (!line.positionals().empty()) throw UsageError("tune takes no positional arguments");
  const std::string method = line.Value("method").value_or("attenuation");
  if (method != "attenuation" && method != "ziegler-nichols") {
    throw UsageError("--method expects attenuation or ziegler-nichols, found \"" + method + "\"");
  }
  const std::string loop_name = line.Value("loop").value_or("inner");
  const std::string controller = line.Value("controller").value_or("pid");
  if (controller != "p" && controller != "pi" && controller != "pid") {
    throw UsageError("--controller expects p, pi or pid, found \"" + controller + "\"");
  }
  const std::string time_base = line.Value("time-base").value_or("period");
  if (time_base != "period" && time_base != "rise") {
    throw UsageError("--time-base expects period or rise, found \"" + time_base + "\"");
  }
  gnc::TuningLoop loop;
  gnc::DerivativeForm form;
  try {
    loop = gnc::ParseTuningLoop(loop_name);
    form = gnc::ParseDerivativeForm(line.Value("derivative").value_or("measurement"));
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
  gnc::VerticalPlantParameters plant;
  plant.thrust_gain_n = NumberOption(line, "thrust-gain-n", plant.thrust_gain_n);
  plant.mass_kg = NumberOption(line, "mass-kg", plant.mass_kg);
  plant.motor_time_constant_s = NumberOption(line, "motor-time-constant-s", plant.motor_time_constant_s);
  for (const FieldError& error : plant.Validate()) throw UsageError("plant " + error.path + ": " + error.message);
  // The outer loop is tuned around a closed inner loop: the paper's published
  // inner gains unless given.
  gnc::PidGains inner{0.037975, 0.117, 0.039};
  inner.kp = NumberOption(line, "inner-kp", inner.kp);
  inner.ti_s = NumberOption(line, "inner-ti-s", inner.ti_s);
  inner.td_s = NumberOption(line, "inner-td-s", inner.td_s);
  const double target = NumberOption(line, "decay-ratio", 0.25);
  if (!(target > 0.0 && target < 1.0)) throw UsageError("--decay-ratio expects a value in (0, 1)");

  const gnc::TransferFunction tuning_plant = gnc::TuningPlant(plant, loop, inner, form);
  nlohmann::json out;
  out["method"] = method;
  out["loop"] = loop_name;
  out["controller"] = controller;
  out["plant"] = {{"thrust_gain_n", plant.thrust_gain_n}, {"mass_kg", plant.mass_kg},
                  {"motor_time_constant_s", plant.motor_time_constant_s}};
  if (loop == gnc::TuningLoop::kOuter) {
    out["inner_gains"] = GainsJson(inner);
    out["derivative"] = gnc::DerivativeFormName(form);
  }
  gnc::PidGains gains;
  if (method == "attenuation") {
    const gnc::AttenuationTuning tuning = gnc::TuneByAttenuation(tuning_plant, target);
    if (!tuning.found) {
      std::cerr << "ridgeline: tune: attenuation method on the " << loop_name << " loop: " << tuning.reason << "\n";
      return kExitInput;
    }
    out["p_only"] = {{"proportional_gain", tuning.proportional_gain},
                     {"proportional_band", 1.0 / tuning.proportional_gain},
                     {"decay_ratio", tuning.decay_ratio},
                     {"period_s", tuning.period_s},
                     {"first_peak_time_s", tuning.first_peak_time_s}};
    out["time_base"] = time_base;
    const bool rise = time_base == "rise";
    gains = controller == "p" ? tuning.p
            : controller == "pi" ? (rise ? tuning.pi_from_rise : tuning.pi)
                                 : (rise ? tuning.pid_from_rise : tuning.pid);
  } else {
    const gnc::ZieglerNicholsTuning tuning = gnc::TuneByZieglerNichols(tuning_plant);
    if (!tuning.found) {
      std::cerr << "ridgeline: tune: Ziegler-Nichols on the " << loop_name << " loop: " << tuning.reason << "\n";
      return kExitInput;
    }
    out["ultimate"] = {{"gain", tuning.ultimate_gain}, {"period_s", tuning.ultimate_period_s}};
    gains = controller == "p" ? tuning.p : controller == "pi" ? tuning.pi : tuning.pid;
  }
  out["gains"] = GainsJson(gains);
  const std::string path = loop == gnc::TuningLoop::kSingle  ? "gnc.height.pid.gains"
                           : loop == gnc::TuningLoop::kInner ? "gnc.height.cascade.inner"
                                                             : "gnc.height.cascade.outer";
  out["spec_override"] = {{path, GainsJson(gains)}};
  // The loop closed with the tuned gains, for a first look.
  gnc::TransferFunction forward, feedback;
  gnc::PidTransferFunctions(gains, form, 0.0, &forward, &feedback);
  const gnc::TransferFunction closed = gnc::CloseLoop(tuning_plant, forward, feedback);
  out["closed_loop"] = {{"derivative", gnc::DerivativeFormName(form)},
                        {"poles", PolesJson(closed.Poles())},
                        {"step", StepMetricsJson(gnc::ComputeStepMetrics(gnc::ComputeStepResponse(closed)))}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace ridgeline::cli
