#include "cli/commands.h"
#include "cli/variant_choice.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/dispersion.h"
#include "cli/command_line.h"
#include "cli/flight_outputs.h"
#include "cli/output_guard.h"
#include "results/flight_margins.h"
#include "results/number_format.h"
#include "sim/flight_simulation.h"

namespace ridgeline::cli {
namespace {

/// A JSON number rounded for reading; "-" when it is null (no value).
std::string Number(const nlohmann::json& value) {
  return value.is_number() ? results::FormatDecimals(value.get<double>()) : "-";
}

void PrintHumanSummary(const nlohmann::json& summary, std::ostream& out) {
  out << "outcome: " << summary["outcome"].get<std::string>() << "  flown: " << Number(summary["flown_s"]) << " s"
      << "  min clearance: " << Number(summary["min_clearance_m"]) << " m\n";
  if (summary.contains("left_world")) {
    const nlohmann::json& world_exit = summary["left_world"];
    const nlohmann::json& where = world_exit["position_m"];
    out << "  left the world's flyable region at t=" << Number(world_exit["t_s"]) << " s, position ("
        << Number(where[0]) << ", " << Number(where[1]) << ", " << Number(where[2])
        << ") m: no evidence past it (enlarge the world's x_range_m / y_range_m or shorten the track)\n";
  }
  for (const nlohmann::json& event : summary["events"]) {
    out << "  " << event["kind"].get<std::string>() << " at t=" << Number(event["t_s"])
        << " s, x=" << Number(event["x_m"]) << " m: adjustment "
        << (event["settled"].get<bool>() ? Number(event["adjustment_time_s"]) + " s" : "unsettled") << ", overshoot "
        << Number(event["overshoot_m"]) << " m\n";
  }
}

/// Replaces the drawn `parameters` by the `--set PATH=VALUE` values and
/// returns the paths set, sorted.
/// @throws SpecError naming the spec, the --set argument and what was expected.
std::vector<std::string> ApplySetValues(const campaigns::CampaignSpec& spec, const std::string& spec_path,
                                        const std::vector<std::string>& arguments, nlohmann::json& parameters) {
  std::vector<std::string> problems;
  std::set<std::string> paths;
  for (const std::string& argument : arguments) {
    const std::string where = spec_path + ": --set " + argument + ": ";
    const std::size_t equals = argument.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == argument.size()) {
      problems.push_back(where + "expected PATH=VALUE (PATH a dispersion's dotted path)");
      continue;
    }
    const std::string path = argument.substr(0, equals);
    const std::string text = argument.substr(equals + 1);
    const auto dispersion = std::ranges::find_if(
        spec.dispersions, [&](const campaigns::DispersionSpec& candidate) { return candidate.path == path; });
    if (dispersion == spec.dispersions.end()) {
      std::string list;
      for (const campaigns::DispersionSpec& candidate : spec.dispersions) {
        list += (list.empty() ? "" : ", ") + candidate.path;
      }
      problems.push_back(where + "/dispersions/" + path + ": expected a dispersion of the spec (" +
                         (list.empty() ? std::string("it has none") : "one of " + list) + ")");
      continue;
    }
    if (!paths.insert(path).second) {
      problems.push_back(where + "/dispersions/" + path + ": set twice");
      continue;
    }
    nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) value = text;
    if (const std::string problem = campaigns::DispersionSupportProblem(*dispersion, value); !problem.empty()) {
      problems.push_back(where + "/dispersions/" + path + ": " + problem + ", found " + text);
      continue;
    }
    parameters[path] = value;
  }
  if (!problems.empty()) throw campaigns::SpecError(problems);
  return {paths.begin(), paths.end()};
}

}  // namespace

namespace {

constexpr OptionSpec kFlyOptions[] = {
    {"variant", "V", "variant to fly (required when the spec has several)"},
    {"seed", "S", "campaign seed [-] in [0, 2^62] (default: the spec's seed)"},
    {"flight", "K", "flight index [-] (default 0): its drawn dispersions and noise streams, as in run"},
    {"set", "PATH=VALUE...",
     "fly the dispersion at dotted PATH at VALUE (a JSON value; a bare word is a string), in its law's support;"
     " repeatable; the other dispersions as --flight K draws them"},
    {"trace", "FILE.csv", "write the full trace, one row per physics step, as CSV"},
    {"ulog", "FILE.ulg", "write the flight as a PX4 ULog (topics: docs/metrics.md)"},
    {"json", nullptr, "print the summary as JSON"},
    {"force", nullptr, "overwrite an existing --trace or --ulog file"},
};

}  // namespace

const CommandSpec kFlySpec{
    "fly", "SPEC [--variant V] [options]",
    "Fly one flight of a campaign spec and print its events, adjustment times and minimum clearance.", kFlyOptions,
    "ridgeline fly campaigns/specs/steps_and_boxes.json --variant cascade --set mission.speed_m_s=0.9 --json"};

int FlyCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kFlySpec);
  const std::string spec_path = RequireOneSpec(line.positionals(), "fly");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  const campaigns::VariantSpec& variant = ChooseVariant(spec, line.Value("variant"), "fly");
  sim::FlightSeed seed;
  seed.campaign_seed =
      line.Value("seed") ? static_cast<std::uint64_t>(line.Integer("seed", 0, 0, (1LL << 62))) : spec.seed;
  seed.flight_index =
      static_cast<std::uint64_t>(line.Integer("flight", 0, 0, campaigns::CampaignSpec::kMaxFlights - 1));

  const auto trace_path = line.Value("trace");
  const auto ulog_path = line.Value("ulog");
  if (const std::string problem = FlightOutputs::Problem(trace_path, ulog_path, line.Has("force")); !problem.empty()) {
    std::cerr << "ridgeline: " << problem << "\n";
    return kExitCannotCreate;
  }
  // Flight K flies its drawn dispersions (of the spec's seed), as in `run`;
  // --set replaces some of them.
  nlohmann::json parameters = campaigns::DrawParameters(spec, static_cast<int>(seed.flight_index));
  const std::vector<std::string> set_paths = ApplySetValues(spec, spec_path, line.Values("set"), parameters);
  const campaigns::FlightSetup setup =
      campaigns::PrepareFlight(spec, variant, static_cast<int>(seed.flight_index), parameters);
  if (!setup.problems.empty()) throw campaigns::SpecError(setup.problems);
  const double log_density = campaigns::DispersionLogDensity(spec.dispersions, spec.correlations, setup.parameters);
  std::unique_ptr<FlightOutputs> outputs;
  try {
    outputs = std::make_unique<FlightOutputs>(trace_path, ulog_path, FlightUlogInfo(variant.name));
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  sim::FlightOptions options;
  options.step_sink = outputs->sink();
  const sim::FlightSummary summary = sim::FlyFlight(setup.scenario, seed, nullptr, options);
  nlohmann::json json = sim::SummaryToJson(summary);
  json["variant"] = variant.name;
  json["seed"] = seed.campaign_seed;
  json["flight"] = seed.flight_index;
  if (!setup.parameters.empty()) json["parameters"] = setup.parameters;
  json["margins"] = results::MarginsToJson(campaigns::FlightMarginsOf(spec, variant.name, summary));
  json["log_density"] = std::isnan(log_density) ? nlohmann::json(nullptr) : nlohmann::json(log_density);
  if (!set_paths.empty()) json["set"] = set_paths;
  try {
    outputs->Commit();
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  if (line.Has("json")) {
    std::cout << json.dump(2) << "\n";
  } else {
    PrintHumanSummary(json, std::cout);
  }
  return 0;
}

}  // namespace ridgeline::cli
