/// @file
/// The `ridgeline` command-line tool.
///
/// Exit codes (sysexits-style so CI can tell them apart):
///   0 success, 64 usage error, 65 input refused (bad spec), 73 output
///   cannot be created, 70 internal error.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/cli/command_line.h"
#include "campaigns/flight_simulation.h"
#include "campaigns/spec_json.h"
#include "campaigns/version.h"

namespace ridgeline::cli {
namespace {

constexpr int kExitUsage = 64;
constexpr int kExitInput = 65;
constexpr int kExitInternal = 70;
constexpr int kExitCannotCreate = 73;

const char* const kUsage =
    "usage: ridgeline <command> [options]\n"
    "\n"
    "commands:\n"
    "  fly SPEC --variant V [--seed S] [--flight K] [--trace FILE.csv] [--json]\n"
    "      fly one flight of a campaign spec and print its summary\n"
    "  run SPEC --out DIR [--threads N] [--flights N] [--variants A,B] [--force]\n"
    "      fly every flight of every variant in parallel; write records and summary.json\n"
    "  validate SPEC\n"
    "      check a spec without flying; print the resolved variants\n"
    "  version\n"
    "      print the version and git revision\n";

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> parts;
  std::string current;
  for (const char c : text) {
    if (c == ',') {
      if (!current.empty()) parts.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) parts.push_back(current);
  return parts;
}

std::string RequireOneSpec(const CommandLine& line, const char* command) {
  if (line.positionals().size() != 1) {
    throw UsageError(std::string(command) + " takes exactly one SPEC file");
  }
  return line.positionals()[0];
}

void PrintHumanSummary(const nlohmann::json& summary, std::ostream& out) {
  out << "outcome: " << summary["outcome"].get<std::string>() << "  flown: " << summary["flown_s"] << " s"
      << "  min clearance: " << summary["min_clearance_m"] << " m\n";
  for (const nlohmann::json& event : summary["events"]) {
    out << "  " << event["kind"].get<std::string>() << " at t=" << event["t_s"] << " s, x=" << event["x_m"]
        << " m: adjustment " << (event["settled"].get<bool>() ? event["adjustment_time_s"].dump() + " s" : "unsettled")
        << ", overshoot " << event["overshoot_m"] << " m\n";
  }
}

int Fly(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, {"variant", "seed", "flight", "trace"}, {"json"});
  const std::string spec_path = RequireOneSpec(line, "fly");
  const auto variant_name = line.Value("variant");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  std::string chosen;
  if (variant_name) {
    chosen = *variant_name;
  } else if (spec.variants.size() == 1) {
    chosen = spec.variants[0].name;
  } else {
    throw UsageError("fly needs --variant (one of the spec's variants)");
  }
  const campaigns::VariantSpec* variant = spec.FindVariant(chosen);
  if (variant == nullptr) {
    std::string names;
    for (const auto& v : spec.variants) names += (names.empty() ? "" : ", ") + v.name;
    throw UsageError("unknown variant \"" + chosen + "\" (the spec has: " + names + ")");
  }
  campaigns::FlightSeed seed;
  seed.campaign_seed = line.Value("seed") ? static_cast<std::uint64_t>(line.Integer("seed", 0, 0, (1LL << 62))) : spec.seed;
  seed.flight_index = static_cast<std::uint64_t>(line.Integer("flight", 0, 0, campaigns::CampaignSpec::kMaxFlights - 1));

  results::FlightTrace trace;
  const auto trace_path = line.Value("trace");
  const campaigns::FlightSummary summary =
      campaigns::FlyFlight(variant->scenario, seed, trace_path ? &trace : nullptr);
  nlohmann::json json = campaigns::SummaryToJson(summary);
  json["variant"] = variant->name;
  json["seed"] = seed.campaign_seed;
  json["flight"] = seed.flight_index;
  if (trace_path) {
    std::ofstream file(*trace_path);
    if (!file) {
      std::cerr << "ridgeline: " << *trace_path << ": cannot create trace file\n";
      return kExitCannotCreate;
    }
    results::WriteTraceCsv(trace, file);
  }
  if (line.Has("json")) {
    std::cout << json.dump(2) << "\n";
  } else {
    PrintHumanSummary(json, std::cout);
  }
  return 0;
}

int Run(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, {"out", "threads", "flights", "variants"}, {"force"});
  const std::string spec_path = RequireOneSpec(line, "run");
  const auto out = line.Value("out");
  if (!out) throw UsageError("run needs --out DIR");
  campaigns::RunOptions options;
  options.output_directory = *out;
  options.threads = static_cast<int>(line.Integer("threads", 0, 1, 1024));
  options.flights = static_cast<int>(line.Integer("flights", 0, 1, campaigns::CampaignSpec::kMaxFlights));
  if (const auto variants = line.Value("variants")) options.variants = SplitComma(*variants);
  options.force = line.Has("force");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  campaigns::CampaignRunSummary run;
  try {
    run = campaigns::RunCampaign(spec, options);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  std::cout << "campaign " << spec.name << ": " << run.flights_flown << " flights (" << run.variants
            << " variants x " << run.flights_per_variant << "), " << run.crashed << " crashed, " << run.diverged
            << " diverged\n";
  for (const auto& [name, variant] : run.summary["variants"].items()) {
    const nlohmann::json& adjustment = variant["adjustment_time_s"];
    std::cout << "  " << name << ": adjustment time " << adjustment["min"] << " .. " << adjustment["max"]
              << " s (mean " << adjustment["mean"] << ", " << adjustment["count"] << " events, "
              << variant["unsettled_events"] << " unsettled), min clearance " << variant["min_clearance_m"]["min"]
              << " m\n";
  }
  std::cout << "records and summary: " << *out << "/summary.json\n";
  return 0;
}

int Validate(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, {}, {});
  const std::string spec_path = RequireOneSpec(line, "validate");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  std::cout << spec_path << ": valid campaign \"" << spec.name << "\", seed " << spec.seed << ", "
            << spec.flights << " flights x " << spec.variants.size() << " variants (";
  for (std::size_t i = 0; i < spec.variants.size(); ++i) std::cout << (i ? ", " : "") << spec.variants[i].name;
  std::cout << ")\n";
  return 0;
}

int Main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "help" || all[0] == "--help" || all[0] == "-h") {
    std::cout << kUsage;
    return all.empty() ? kExitUsage : 0;
  }
  const std::string command = all[0];
  const std::vector<std::string> arguments(all.begin() + 1, all.end());
  try {
    if (command == "fly") return Fly(arguments);
    if (command == "run") return Run(arguments);
    if (command == "validate") return Validate(arguments);
    if (command == "version" || command == "--version") {
      std::cout << "ridgeline " << campaigns::kVersion << " (" << campaigns::kGitRevision << ")\n";
      return 0;
    }
    throw UsageError("unknown command \"" + command + "\"");
  } catch (const UsageError& error) {
    std::cerr << "ridgeline: " << error.what() << "\n\n" << kUsage;
    return kExitUsage;
  } catch (const campaigns::SpecError& error) {
    std::cerr << "ridgeline: spec refused:\n" << error.what() << "\n";
    return kExitInput;
  } catch (const std::exception& error) {
    std::cerr << "ridgeline: internal error: " << error.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace
}  // namespace ridgeline::cli

int main(int argc, char** argv) { return ridgeline::cli::Main(argc, argv); }
