/// @file
/// `ridgeline paper`: the paper's Table 3 recomputed from G_h(s) and the
/// published gains, and its carton-box experiment, each beside the paper's
/// values (docs/paper-reproduction.md explains the differences).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "campaigns/campaign_spec.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/tuning_json.h"
#include "gnc/cascade_height_controller.h"
#include "gnc/height_loop_analysis.h"
#include "gnc/single_loop_height_controller.h"
#include "sim/flight_simulation.h"
#include "sim/nonlinear_loop_tuning.h"
#include "sim/platform_step.h"

namespace ridgeline::cli {

namespace {

/// Paper Table 3 (set height 3 m): Mp [%], ts [s], tr [s], tp [s].
struct PaperTable3Column {
  double overshoot_percent, settling_time_s, rise_time_s, peak_time_s;
};
constexpr PaperTable3Column kPaperPid{12.6, 4.427, 0.807, 1.338};
constexpr PaperTable3Column kPaperCascade{4.6, 1.352, 0.540, 0.190};

struct AdjustmentRange {
  int events = 0, settled = 0, crashed = 0;
  double min_s = std::nan(""), max_s = std::nan(""), mean_s = std::nan("");
  double min_clearance_m = std::numeric_limits<double>::infinity();
};

AdjustmentRange FlyVariant(const campaigns::CampaignSpec& spec, const std::string& variant_name, int flights) {
  const campaigns::VariantSpec* variant = spec.FindVariant(variant_name);
  if (variant == nullptr) throw UsageError("the spec has no variant \"" + variant_name + "\"");
  AdjustmentRange range;
  double sum = 0.0;
  for (int k = 0; k < flights; ++k) {
    const sim::FlightSummary summary = sim::FlyFlight(variant->scenario, {spec.seed, static_cast<std::uint64_t>(k)});
    if (summary.outcome == results::FlightOutcome::kCrashed) ++range.crashed;
    range.min_clearance_m = std::min(range.min_clearance_m, summary.metrics.min_clearance_m);
    for (const auto& event : summary.metrics.events) {
      ++range.events;
      if (!event.adjustment_time_s) continue;
      const double t = *event.adjustment_time_s;
      ++range.settled;
      sum += t;
      range.min_s = range.settled == 1 ? t : std::min(range.min_s, t);
      range.max_s = range.settled == 1 ? t : std::max(range.max_s, t);
    }
  }
  if (range.settled > 0) range.mean_s = sum / range.settled;
  return range;
}

gnc::StepResponseMetrics NonlinearStep(const campaigns::CampaignSpec& spec, const std::string& variant_name) {
  const campaigns::VariantSpec* variant = spec.FindVariant(variant_name);
  if (variant == nullptr) throw UsageError("the spec has no variant \"" + variant_name + "\"");
  return sim::PlatformStepResponse(variant->scenario, {spec.seed, 0});
}

/// The attenuation method on the cascade's inner loop and Ziegler-Nichols on
/// its outer loop, flown on the variant's vehicle (sim/nonlinear_loop_tuning.h)
/// beside the linear model of the same vehicle.
struct VehicleTuning {
  sim::NonlinearAttenuationResult inner;
  sim::NonlinearZieglerNicholsResult outer;
};

VehicleTuning TuneVehicle(const sim::ScenarioSpec& scenario) {
  sim::NonlinearTuningPlant plant;
  plant.vehicle = scenario.vehicle;
  plant.attitude = scenario.gnc.attitude;
  plant.mixer = scenario.gnc.mixer.Priority();
  plant.thrust_gain_n = scenario.gnc.height.thrust_gain_n;
  plant.cascade = scenario.gnc.height.cascade;
  const sim::NonlinearTuningConfig config;
  VehicleTuning tuning;
  plant.loop = gnc::TuningLoop::kInner;
  tuning.inner = sim::TuneByAttenuationOnVehicle(plant, config, 0.25);
  plant.loop = gnc::TuningLoop::kOuter;
  tuning.outer = sim::TuneByZieglerNicholsOnVehicle(plant, config);
  return tuning;
}

std::string Cell(double value, int decimals = 3) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace

namespace {

constexpr OptionSpec kPaperOptions[] = {
    {"spec", "FILE", "carton-box spec (default campaigns/specs/carton_box.json)"},
    {"flights", "N", "flights per controller [-] in [1, 10000] (default: the spec's)"},
    {"no-flights", nullptr, "the linear-model tables only (no flights)"},
    {"json", nullptr, "print JSON"},
};

}  // namespace

const CommandSpec kPaperSpec{"paper", "[options]",
                             "The paper's Table 3 and carton-box experiment recomputed beside the published values.",
                             kPaperOptions, "ridgeline paper --no-flights"};

int PaperCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kPaperSpec);
  if (!line.positionals().empty()) throw UsageError("paper takes no positional arguments");
  const gnc::VerticalPlantParameters plant;  // the paper's Table 4
  const gnc::PidGains single = gnc::SingleLoopHeightConfig{}.gains;
  const gnc::CascadeHeightConfig cascade_gains;

  struct Column {
    std::string name;
    gnc::TransferFunction closed;
    gnc::StepResponseMetrics metrics;
  };
  std::vector<Column> columns;
  for (const gnc::DerivativeForm form : {gnc::DerivativeForm::kOnError, gnc::DerivativeForm::kOnMeasurement}) {
    Column column;
    column.name = std::string("pid_derivative_on_") + gnc::DerivativeFormName(form);
    column.closed = gnc::SingleLoopClosedLoop(plant, single, form);
    columns.push_back(column);
  }
  for (const gnc::DerivativeForm form : {gnc::DerivativeForm::kOnError, gnc::DerivativeForm::kOnMeasurement}) {
    Column column;
    column.name = std::string("cascade_derivative_on_") + gnc::DerivativeFormName(form);
    column.closed = gnc::CascadeClosedLoop(plant, cascade_gains.inner, cascade_gains.outer, form);
    columns.push_back(column);
  }
  for (Column& column : columns) column.metrics = gnc::ComputeStepMetrics(gnc::ComputeStepResponse(column.closed));

  const bool fly = !line.Has("no-flights");
  AdjustmentRange pid_range, cascade_range;
  gnc::StepResponseMetrics pid_nonlinear, cascade_nonlinear;
  int flights = 0;
  VehicleTuning vehicle_tuning;
  const std::string spec_path = line.Value("spec").value_or("campaigns/specs/carton_box.json");
  if (fly) {
    const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
    const campaigns::VariantSpec* cascade_variant = spec.FindVariant("cascade");
    if (cascade_variant == nullptr) throw UsageError("the spec has no variant \"cascade\"");
    vehicle_tuning = TuneVehicle(cascade_variant->scenario);
    pid_nonlinear = NonlinearStep(spec, "pid");
    cascade_nonlinear = NonlinearStep(spec, "cascade");
    flights = static_cast<int>(line.Integer("flights", spec.flights, 1, 10000));
    pid_range = FlyVariant(spec, "pid", flights);
    cascade_range = FlyVariant(spec, "cascade", flights);
  }

  if (line.Has("json")) {
    nlohmann::json out;
    out["table3"]["definitions"] = {
        {"model",
         "G_h(s) = (K/m) / (s^2 (Tm s + 1)), K 1542 N, m 1.2 kg, Tm 0.153 s; unit step (linear: 3 m scales out)"},
        {"overshoot", "100 (max y - y_f) / y_f"},
        {"rise", "10-90% and 0-100% (first reach of y_f)"},
        {"peak", "time of max y"},
        {"settling", "last exit from the 2% and 5% bands"}};
    out["table3"]["paper"]["pid"] = {{"overshoot_percent", kPaperPid.overshoot_percent},
                                     {"settling_time_s", kPaperPid.settling_time_s},
                                     {"rise_time_s", kPaperPid.rise_time_s},
                                     {"peak_time_s", kPaperPid.peak_time_s}};
    out["table3"]["paper"]["cascade"] = {{"overshoot_percent", kPaperCascade.overshoot_percent},
                                         {"settling_time_s", kPaperCascade.settling_time_s},
                                         {"rise_time_s", kPaperCascade.rise_time_s},
                                         {"peak_time_s", kPaperCascade.peak_time_s}};
    for (const Column& column : columns) {
      out["table3"]["ridgeline"][column.name] = {{"step", StepMetricsJson(column.metrics)},
                                                 {"poles", PolesJson(column.closed.Poles())},
                                                 {"zeros", PolesJson(column.closed.Zeros())}};
    }
    if (fly) {
      const auto range_json = [](const AdjustmentRange& r, double paper_min, double paper_max) {
        return nlohmann::json{{"events", r.events},
                              {"settled", r.settled},
                              {"crashed_flights", r.crashed},
                              {"adjustment_min_s", NumberOrNull(r.min_s)},
                              {"adjustment_max_s", NumberOrNull(r.max_s)},
                              {"adjustment_mean_s", NumberOrNull(r.mean_s)},
                              {"min_clearance_m", NumberOrNull(r.min_clearance_m)},
                              {"paper_min_s", paper_min},
                              {"paper_max_s", paper_max}};
      };
      out["table3_nonlinear"] = {
          {"definitions",
           "full simulation flown off a 3 m platform at 3 m set clearance; y = (c + 3 - clearance) / 3, y_f = 1"},
          {"pid", StepMetricsJson(pid_nonlinear)},
          {"cascade", StepMetricsJson(cascade_nonlinear)}};
      const auto& inner = vehicle_tuning.inner;
      const auto& outer = vehicle_tuning.outer;
      out["tuning_on_vehicle"] = {
          {"definitions",
           "P-only experiments on the 6-DOF vehicle of the cascade variant (true feedback, 1 kHz, "
           "step with a 2% thrust kick); linear = G_v, G_h with the vehicle's m, Tm and K"},
          {"inner_attenuation",
           {{"found", inner.tuning.found},
            {"reason", inner.tuning.reason},
            {"proportional_gain", inner.tuning.proportional_gain},
            {"decay_ratio", NumberOrNull(inner.tuning.decay_ratio)},
            {"period_s", inner.tuning.period_s},
            {"pid", {{"kp", inner.tuning.pid.kp}, {"ti_s", inner.tuning.pid.ti_s}, {"td_s", inner.tuning.pid.td_s}}},
            {"linear_proportional_gain", inner.linear.proportional_gain},
            {"linear_period_s", inner.linear.period_s}}},
          {"outer_ziegler_nichols",
           {{"found", outer.tuning.found},
            {"reason", outer.tuning.reason},
            {"ultimate_gain", outer.tuning.ultimate_gain},
            {"ultimate_period_s", outer.tuning.ultimate_period_s},
            {"pid", {{"kp", outer.tuning.pid.kp}, {"ti_s", outer.tuning.pid.ti_s}, {"td_s", outer.tuning.pid.td_s}}},
            {"linear_ultimate_gain", outer.linear.ultimate_gain},
            {"linear_ultimate_period_s", outer.linear.ultimate_period_s}}}};
      out["carton_box"] = {{"spec", spec_path},
                           {"flights_per_controller", flights},
                           {"pid", range_json(pid_range, 1.13, 1.66)},
                           {"cascade", range_json(cascade_range, 0.43, 0.75)}};
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }

  std::cout << "Table 3 recomputed on the linear model G_h(s) = 8398.7 / (s^2 (s + 6.54)), published gains, unit step\n"
            << "(rise 10-90% and 0-100%; peak = time of max; settling = last exit from the band)\n\n";
  std::printf("%-22s %9s %11s %11s %9s %11s %11s\n", "index", "paper PID", "PID D(e)", "PID D(y)", "paper cas",
              "cas D(e)", "cas D(y)");
  const auto row = [&](const char* label, double paper_pid, double paper_cascade, auto pick) {
    std::printf("%-22s %9s %11s %11s %9s %11s %11s\n", label, Cell(paper_pid).c_str(), Cell(pick(columns[0])).c_str(),
                Cell(pick(columns[1])).c_str(), Cell(paper_cascade).c_str(), Cell(pick(columns[2])).c_str(),
                Cell(pick(columns[3])).c_str());
  };
  row("overshoot Mp [%]", kPaperPid.overshoot_percent, kPaperCascade.overshoot_percent,
      [](const Column& c) { return c.metrics.overshoot_percent; });
  row("rise tr 10-90 [s]", kPaperPid.rise_time_s, kPaperCascade.rise_time_s,
      [](const Column& c) { return c.metrics.rise_time_10_90_s; });
  row("rise tr 0-100 [s]", kPaperPid.rise_time_s, kPaperCascade.rise_time_s,
      [](const Column& c) { return c.metrics.rise_time_0_100_s; });
  row("peak tp [s]", kPaperPid.peak_time_s, kPaperCascade.peak_time_s,
      [](const Column& c) { return c.metrics.peak_time_s; });
  row("settling ts 2% [s]", kPaperPid.settling_time_s, kPaperCascade.settling_time_s,
      [](const Column& c) { return c.metrics.settling_time_2_percent_s; });
  row("settling ts 5% [s]", kPaperPid.settling_time_s, kPaperCascade.settling_time_s,
      [](const Column& c) { return c.metrics.settling_time_5_percent_s; });
  std::cout << "\nclosed-loop poles (D(e): derivative on error; D(y): on measurement)\n";
  for (const Column& column : columns) {
    std::cout << "  " << column.name << ":";
    for (const auto& pole : column.closed.Poles()) {
      std::printf(" %.4g%+.4gj", pole.real(), pole.imag());
    }
    std::cout << "\n";
  }
  if (fly) {
    std::cout << "\nTable 3 on the nonlinear simulation (flown off a 3 m platform at 3 m set clearance,\n"
                 "seed flight 0, true clearance; same definitions)\n";
    std::printf("%-22s %9s %11s %9s %11s\n", "index", "paper PID", "PID", "paper cas", "cascade");
    const auto nonlinear_row = [&](const char* label, double paper_pid, double paper_cascade, auto pick) {
      std::printf("%-22s %9s %11s %9s %11s\n", label, Cell(paper_pid).c_str(), Cell(pick(pid_nonlinear)).c_str(),
                  Cell(paper_cascade).c_str(), Cell(pick(cascade_nonlinear)).c_str());
    };
    using M = gnc::StepResponseMetrics;
    nonlinear_row("overshoot Mp [%]", kPaperPid.overshoot_percent, kPaperCascade.overshoot_percent,
                  [](const M& m) { return m.overshoot_percent; });
    nonlinear_row("rise tr 10-90 [s]", kPaperPid.rise_time_s, kPaperCascade.rise_time_s,
                  [](const M& m) { return m.rise_time_10_90_s; });
    nonlinear_row("rise tr 0-100 [s]", kPaperPid.rise_time_s, kPaperCascade.rise_time_s,
                  [](const M& m) { return m.rise_time_0_100_s; });
    nonlinear_row("peak tp [s]", kPaperPid.peak_time_s, kPaperCascade.peak_time_s,
                  [](const M& m) { return m.peak_time_s; });
    nonlinear_row("settling ts 2% [s]", kPaperPid.settling_time_s, kPaperCascade.settling_time_s,
                  [](const M& m) { return m.settling_time_2_percent_s; });
    nonlinear_row("settling ts 5% [s]", kPaperPid.settling_time_s, kPaperCascade.settling_time_s,
                  [](const M& m) { return m.settling_time_5_percent_s; });
    const auto& inner = vehicle_tuning.inner;
    const auto& outer = vehicle_tuning.outer;
    std::cout << "\nTuning on the vehicle (P-only experiments on the 6-DOF model, 1 kHz, true feedback) beside\n"
                 "the linear model of the same vehicle (m 1.12 kg)\n";
    std::printf("%-34s %11s %11s %11s\n", "", "vehicle", "linear", "paper");
    std::printf("%-34s %11s %11s %11s\n", "inner 4:1 gain K_s", Cell(inner.tuning.proportional_gain, 5).c_str(),
                Cell(inner.linear.proportional_gain, 5).c_str(), "-");
    std::printf("%-34s %11s %11s %11s\n", "inner 4:1 period T_s [s]", Cell(inner.tuning.period_s).c_str(),
                Cell(inner.linear.period_s).c_str(), "-");
    std::printf("%-34s %11s %11s %11s\n", "inner PID Kp (Table 2)", Cell(inner.tuning.pid.kp, 5).c_str(),
                Cell(inner.linear.pid.kp, 5).c_str(), "0.037975");
    std::printf("%-34s %11s %11s %11s\n", "outer ultimate gain K_u", Cell(outer.tuning.ultimate_gain).c_str(),
                Cell(outer.linear.ultimate_gain).c_str(), "-");
    std::printf("%-34s %11s %11s %11s\n", "outer ultimate period T_u [s]", Cell(outer.tuning.ultimate_period_s).c_str(),
                Cell(outer.linear.ultimate_period_s).c_str(), "-");
    std::cout << "\nCarton box (" << spec_path << ", " << flights << " flights per controller, one crossing each)\n";
    std::printf("%-9s %7s %8s %18s %8s %18s %8s\n", "control", "events", "settled", "adjustment [s]", "mean",
                "paper [s]", "crashed");
    const auto print = [](const char* name, const AdjustmentRange& r, const char* paper) {
      std::printf("%-9s %7d %8d %8s - %-7s %8s %18s %8d\n", name, r.events, r.settled, Cell(r.min_s).c_str(),
                  Cell(r.max_s).c_str(), Cell(r.mean_s).c_str(), paper, r.crashed);
    };
    print("pid", pid_range, "1.13 - 1.66");
    print("cascade", cascade_range, "0.43 - 0.75");
  }
  return 0;
}

}  // namespace ridgeline::cli
