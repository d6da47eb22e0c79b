/// @file
/// `ridgeline tune`: the paper's attenuation-curve method (Table 2) and
/// Ziegler-Nichols, automated on the linear vertical-channel model
/// (`--plant linear`, the default) or as closed-loop experiments on the
/// nonlinear 6-DOF vehicle (`--plant nonlinear`, sim/nonlinear_loop_tuning.h).

#include <charconv>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "campaigns/campaign_spec.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/tuning_json.h"
#include "cli/variant_choice.h"
#include "gnc/height_loop_analysis.h"
#include "sim/nonlinear_loop_tuning.h"
#include "sim/scenario_spec.h"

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

nlohmann::json AttenuationJson(const gnc::AttenuationTuning& tuning) {
  if (!tuning.found) return {{"found", false}, {"reason", tuning.reason}};
  return {{"found", true},
          {"proportional_gain", tuning.proportional_gain},
          {"proportional_band", 1.0 / tuning.proportional_gain},
          {"decay_ratio", NumberOrNull(tuning.decay_ratio)},
          {"period_s", NumberOrNull(tuning.period_s)},
          {"first_peak_time_s", NumberOrNull(tuning.first_peak_time_s)}};
}

nlohmann::json UltimateJson(const gnc::ZieglerNicholsTuning& tuning) {
  nlohmann::json out = {{"found", tuning.found}};
  if (!tuning.found) out["reason"] = tuning.reason;
  if (tuning.ultimate_gain > 0.0) {
    out["gain"] = tuning.ultimate_gain;
    out["period_s"] = tuning.ultimate_period_s;
  }
  return out;
}

gnc::PidGains PickAttenuation(const gnc::AttenuationTuning& tuning, const std::string& controller, bool rise) {
  return controller == "p"    ? tuning.p
         : controller == "pi" ? (rise ? tuning.pi_from_rise : tuning.pi)
                              : (rise ? tuning.pid_from_rise : tuning.pid);
}

gnc::PidGains PickZieglerNichols(const gnc::ZieglerNicholsTuning& tuning, const std::string& controller) {
  return controller == "p" ? tuning.p : controller == "pi" ? tuning.pi : tuning.pid;
}

std::string SpecPath(gnc::TuningLoop loop) {
  return loop == gnc::TuningLoop::kSingle  ? "gnc.height.pid.gains"
         : loop == gnc::TuningLoop::kInner ? "gnc.height.cascade.inner"
                                           : "gnc.height.cascade.outer";
}

/// `tune --plant nonlinear`: the experiments of sim/nonlinear_loop_tuning.h
/// on the spec's vehicle (or the default Table 1 vehicle), beside the linear
/// model of the same vehicle.
int TuneOnVehicle(const CommandLine& line, const std::string& method, const std::string& loop_name,
                  gnc::TuningLoop loop, const std::string& controller, const std::string& time_base, double target) {
  for (const char* linear_only : {"thrust-gain-n", "mass-kg", "motor-time-constant-s"}) {
    if (line.Value(linear_only)) {
      throw UsageError(std::string("--") + linear_only +
                       " sets the linear model; with --plant nonlinear the plant is the spec's vehicle");
    }
  }
  if (line.Value("derivative").value_or("measurement") != "measurement") {
    throw UsageError("--plant nonlinear flies the derivative on the measurement (as the controllers do)");
  }
  sim::ScenarioSpec scenario;  // default: Table 1 vehicle, default GNC
  std::string source = "defaults (Table 1 vehicle, default gnc)";
  if (const auto spec_path = line.Value("spec")) {
    const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(*spec_path);
    const campaigns::VariantSpec* variant = &ChooseVariant(spec, line.Value("variant"), "tune --spec");
    const std::string& chosen = variant->name;
    scenario = variant->scenario;
    source = *spec_path + " variant " + chosen;
  } else if (line.Value("variant")) {
    throw UsageError("--variant needs --spec");
  }
  sim::NonlinearTuningPlant plant;
  plant.vehicle = scenario.vehicle;
  plant.attitude = scenario.gnc.attitude;
  plant.mixer = scenario.gnc.mixer.Priority();
  plant.thrust_gain_n = scenario.gnc.height.thrust_gain_n;
  plant.loop = loop;
  plant.cascade = scenario.gnc.height.cascade;
  plant.cascade.inner.kp = NumberOption(line, "inner-kp", plant.cascade.inner.kp);
  plant.cascade.inner.ti_s = NumberOption(line, "inner-ti-s", plant.cascade.inner.ti_s);
  plant.cascade.inner.td_s = NumberOption(line, "inner-td-s", plant.cascade.inner.td_s);
  for (const FieldError& error : plant.cascade.inner.Validate())
    throw UsageError("inner gains " + error.path + ": " + error.message);
  sim::NonlinearTuningConfig config;
  config.step_size = NumberOption(line, "step", config.step_size);
  config.hover_clearance_m = NumberOption(line, "clearance-m", config.hover_clearance_m);
  for (const FieldError& error : config.Validate()) {
    throw UsageError("--" + std::string(error.path == "step_size" ? "step" : "clearance-m") + ": " + error.message);
  }

  nlohmann::json out;
  out["method"] = method;
  out["loop"] = loop_name;
  out["controller"] = controller;
  const gnc::VerticalPlantParameters linearised = plant.Linearised();
  out["plant"] = {{"model", "nonlinear"},
                  {"source", source},
                  {"thrust_gain_n", linearised.thrust_gain_n},
                  {"mass_kg", linearised.mass_kg},
                  {"motor_time_constant_s", linearised.motor_time_constant_s},
                  {"ground_effect", plant.vehicle.ground_effect}};
  out["experiment"] = {{"feedback", "true height, vertical velocity and acceleration (no sensor noise, no estimator)"},
                       {"hover_clearance_m", config.hover_clearance_m},
                       {"step", config.step_size > 0.0 ? nlohmann::json(config.step_size) : nlohmann::json("auto")},
                       {"step_unit", loop == gnc::TuningLoop::kInner ? "m/s" : "m"},
                       {"thrust_step_fraction",
                        config.step_size > 0.0 ? nlohmann::json(nullptr) : nlohmann::json(config.thrust_step_fraction)},
                       {"control_rate_hz", plant.vehicle.integration_rate_hz}};
  if (loop == gnc::TuningLoop::kOuter) out["inner_gains"] = GainsJson(plant.cascade.inner);
  const std::string path = SpecPath(loop);
  const bool rise = time_base == "rise";
  nlohmann::json linear = {{"plant",
                            {{"thrust_gain_n", linearised.thrust_gain_n},
                             {"mass_kg", linearised.mass_kg},
                             {"motor_time_constant_s", linearised.motor_time_constant_s}}}};
  bool found = false;
  std::string reason;
  gnc::PidGains gains;
  if (method == "attenuation") {
    const sim::NonlinearAttenuationResult result = sim::TuneByAttenuationOnVehicle(plant, config, target);
    out["time_base"] = time_base;
    out["experiments"] = result.experiments;
    out["p_only"] = AttenuationJson(result.tuning);
    out["p_only"]["motor_saturated"] = result.motor_saturated;
    linear["p_only"] = AttenuationJson(result.linear);
    if (result.linear.found) linear["gains"] = GainsJson(PickAttenuation(result.linear, controller, rise));
    found = result.tuning.found;
    reason = result.tuning.reason;
    if (found) gains = PickAttenuation(result.tuning, controller, rise);
  } else {
    const sim::NonlinearZieglerNicholsResult result = sim::TuneByZieglerNicholsOnVehicle(plant, config);
    out["experiments"] = result.experiments;
    out["ultimate"] = UltimateJson(result.tuning);
    out["ultimate"]["cycle_amplitude_ratio_below"] = NumberOrNull(result.cycle_amplitude_ratio);
    out["ultimate"]["motor_saturated"] = result.motor_saturated;
    linear["ultimate"] = UltimateJson(result.linear);
    if (result.linear.found) linear["gains"] = GainsJson(PickZieglerNichols(result.linear, controller));
    found = result.tuning.found;
    reason = result.tuning.reason;
    if (found) gains = PickZieglerNichols(result.tuning, controller);
  }
  out["linear"] = linear;
  if (!found) {
    std::cout << out.dump(2) << "\n";
    std::cerr << "ridgeline: tune: " << method << " on the " << loop_name << " loop of the vehicle: " << reason << "\n";
    return kExitInput;
  }
  out["gains"] = GainsJson(gains);
  out["spec_override"] = {{path, GainsJson(gains)}};
  std::cout << out.dump(2) << "\n";
  return 0;
}

constexpr OptionSpec kTuneOptions[] = {
    {"method", "M", "attenuation (default) or ziegler-nichols"},
    {"loop", "L", "single, inner (default) or outer"},
    {"controller", "C", "p, pi or pid (default)"},
    {"decay-ratio", "R", "target decay ratio of the attenuation method [-] in (0, 1) (default 0.25)"},
    {"time-base", "T", "period (default) or rise: the time the attenuation rules scale"},
    {"derivative", "D", "measurement (default) or error: what the D term differentiates"},
    {"inner-kp", "K", "inner (velocity) loop Kp1 [s/m] around which --loop outer is tuned (default 0.037975)"},
    {"inner-ti-s", "T", "inner loop Ti1 [s] (default 0.117)"},
    {"inner-td-s", "T", "inner loop Td1 [s] (default 0.039)"},
    {"thrust-gain-n", "K", "linear model: thrust per unit command K [N] (default 1542, Table 4)"},
    {"mass-kg", "M", "linear model: vehicle mass [kg] (default 1.2)"},
    {"motor-time-constant-s", "T", "linear model: motor time constant Tm [s] (default 0.153)"},
    {"plant", "P", "linear (default) or nonlinear: experiments on the 6-DOF vehicle"},
    {"spec", "FILE", "nonlinear plant: campaign spec whose vehicle is tuned"},
    {"variant", "V", "nonlinear plant: variant of --spec"},
    {"step", "U",
     "nonlinear plant: setpoint step, [m/s] inner loop, [m] single/outer (default 0: sized per experiment)"},
    {"clearance-m", "H", "nonlinear plant: hover height of the experiments [m] (default 5)"},
};

}  // namespace

const CommandSpec kTuneSpec{
    "tune", "[options]",
    "Tune a height loop by the attenuation curve or Ziegler-Nichols, on the linear model or by\n"
    "experiments on the 6-DOF vehicle; print the gains as JSON for a spec.",
    kTuneOptions, "ridgeline tune --method ziegler-nichols --loop outer"};

int TuneCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kTuneSpec);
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
  const double target = NumberOption(line, "decay-ratio", 0.25);
  if (!(target > 0.0 && target < 1.0)) throw UsageError("--decay-ratio expects a value in (0, 1)");
  const std::string plant_kind = line.Value("plant").value_or("linear");
  if (plant_kind == "nonlinear") return TuneOnVehicle(line, method, loop_name, loop, controller, time_base, target);
  if (plant_kind != "linear") throw UsageError("--plant expects linear or nonlinear, found \"" + plant_kind + "\"");
  for (const char* nonlinear_only : {"spec", "variant", "step", "clearance-m"}) {
    if (line.Value(nonlinear_only)) throw UsageError(std::string("--") + nonlinear_only + " needs --plant nonlinear");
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

  const gnc::TransferFunction tuning_plant = gnc::TuningPlant(plant, loop, inner, form);
  nlohmann::json out;
  out["method"] = method;
  out["loop"] = loop_name;
  out["controller"] = controller;
  out["plant"] = {{"model", "linear"},
                  {"thrust_gain_n", plant.thrust_gain_n},
                  {"mass_kg", plant.mass_kg},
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
    gains = controller == "p"    ? tuning.p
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
