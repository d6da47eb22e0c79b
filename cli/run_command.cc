#include "cli/commands.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/until_decided.h"
#include "cli/command_line.h"
#include "cli/stop_request.h"
#include "results/flight_table_loader.h"
#include "results/gates.h"
#include "results/json_input.h"
#include "results/number_format.h"

namespace ridgeline::cli {
namespace {

/// A JSON number rounded for reading; "-" when it is null (no value).
std::string Number(const nlohmann::json& value) {
  return value.is_number() ? results::FormatDecimals(value.get<double>()) : "-";
}

/// A refused flag combination of --until-decided: exit 65 with `message`.
int Refuse(const std::string& message) {
  std::cerr << "ridgeline: run: " << message << "\n";
  return kExitInput;
}

/// The until-decided options of `line` (flags checked by the caller).
struct UntilFlags {
  bool enabled = false;
  long long batch = 0;        ///< 0 = not given
  long long max_flights = 0;  ///< 0 = not given
};

/// Flies `spec` until decided and prints why it stopped; returns the exit code.
int RunUntilDecidedCommand(const campaigns::CampaignSpec& spec, const std::string& spec_path,
                           const campaigns::RunOptions& options, const UntilFlags& flags,
                           const std::optional<std::string>& gates_file) {
  campaigns::UntilDecidedOptions until;
  if (spec.design != campaigns::SamplingDesign::kRandom && spec.design != campaigns::SamplingDesign::kSobol) {
    return Refuse(spec.source + ": /design: " + std::string(EnumName(spec.design)) + " is defined over the " +
                  std::to_string(spec.flights) +
                  " declared flights and cannot grow batch by batch (--until-decided needs design random or sobol)");
  }
  until.max_flights = static_cast<int>(flags.max_flights > 0 ? flags.max_flights : spec.flights);
  until.batch = static_cast<int>(flags.batch > 0 ? flags.batch : std::min(10, until.max_flights));
  if (until.max_flights < until.batch) {
    return Refuse("--max-flights " + std::to_string(until.max_flights) + " is below --batch " +
                  std::to_string(until.batch) + " (the cap must allow one batch)");
  }
  campaigns::UntilDecidedSummary summary;
  try {
    nlohmann::json gates_json = gates_file ? results::ReadJsonFile(*gates_file) : spec.gates;
    const std::string source = gates_file ? *gates_file : spec.source + " /gates";
    if (gates_json.is_null())
      return Refuse(spec.source + ": /gates: missing (--until-decided needs gates; or pass --gates FILE)");
    until.gates = results::ParseGates(gates_json, source);
    until.gates_json = gates_json;
    if (until.gates.empty()) return Refuse(source + ": no gates to decide");
    if (options.shard.count > 1) {
      campaigns::CampaignRunSummary run;
      try {
        run = campaigns::RunUntilDecidedShard(spec, options, until);
      } catch (const std::invalid_argument& error) {
        return Refuse(error.what());
      }
      if (run.interrupted) {
        std::cout << "interrupted: finished flights are kept; run the same command again to continue\n";
        return kExitInterrupted;
      }
      std::cout << "campaign " << spec.name << ": shard " << options.shard.index << "/" << options.shard.count
                << " of the until-decided look at " << options.flights << " flights per variant: " << run.flights_flown
                << " flights flown, " << run.flights_resumed
                << " kept; merge the shards, then `ridgeline gate MERGED` decides (exit 2: fly the next look)\n";
      if (run.infrastructure_errors > 0) {
        std::cerr << "ridgeline: " << run.infrastructure_errors << " flights ended in an infrastructure error\n";
        return kExitInternal;
      }
      return 0;
    }
    summary = campaigns::RunUntilDecided(spec, options, until);
  } catch (const results::InputError& error) {
    return Refuse(error.what());
  } catch (const results::JsonInputError& error) {
    return Refuse(error.what());
  }
  std::cout << "campaign " << spec.name << ": until decided, " << summary.flights_flown << " flights flown";
  if (summary.flights_resumed > 0) std::cout << ", " << summary.flights_resumed << " kept from before";
  std::cout << " (" << summary.last.variants << " variants x " << summary.flights_per_variant << " flights, batches of "
            << until.batch << ", cap " << until.max_flights << ")\n";
  if (summary.reason == campaigns::StopReason::kInterrupted) {
    std::cout << "interrupted: finished flights are kept; continue with: ridgeline run " << spec_path << " --out "
              << options.output_directory << " --until-decided --batch " << until.batch << " --max-flights "
              << until.max_flights << " --resume\n";
    return kExitInterrupted;
  }
  const std::vector<results::GateResult> plain = results::GateResults(summary.gates);
  std::cout << "stopped: " << campaigns::StopReasonName(summary.reason) << " at " << summary.flights_per_variant
            << " flights per variant";
  switch (summary.reason) {
    case campaigns::StopReason::kDecided:
      std::cout << " (every gate is PASS or FAIL)";
      break;
    case campaigns::StopReason::kCap:
      std::cout << " (the cap; undecided gates are INCONCLUSIVE with the flights still needed)";
      break;
    case campaigns::StopReason::kNoEvidence:
      std::cout << " (flights that are no evidence: no gate on their variant can pass)";
      break;
    case campaigns::StopReason::kInterrupted:
      break;
  }
  std::cout << "\n" << results::GatesTable(plain);
  for (const results::SequentialGateResult& gate : summary.gates) {
    std::cout << "  " << gate.result.variant << " / " << gate.result.gate.name << ": "
              << results::SequentialTestName(gate.test);
    if (gate.decided_at > 0) std::cout << ", decided at " << gate.decided_at << " flights";
    std::cout << "; " << gate.result.detail << "\n";
  }
  std::cout << "records and summary: " << options.output_directory << "/summary.json\n";
  if (summary.last.infrastructure_errors > 0) {
    std::cerr << "ridgeline: " << summary.last.infrastructure_errors << " flights ended in an infrastructure error "
              << "(their records say why: /result/error)\n";
    return kExitInternal;
  }
  const int code = results::GateExitCode(plain);
  return code;
}

}  // namespace

namespace {

constexpr OptionSpec kRunOptions[] = {
    {"out", "DIR", "campaign directory to write (required)"},
    {"threads", "N", "worker threads [-] in [1, 1024] (default: every core); results do not depend on it"},
    {"flights", "N", "flights per variant [-] in [1, 10000000] (default: the spec's flights)"},
    {"variants", "A,B", "fly only these variants (comma-separated names)"},
    {"resume", nullptr, "continue the campaign in DIR: keep its verified records, fly the missing ones"},
    {"dry-run", nullptr, "fly nothing; write every flight's drawn parameters to DIR/parameters.csv"},
    {"shard", "I/N", "fly shard I of N [-] (0 <= I < N): flights I, I+N, I+2N, ..."},
    kShardCountOption,
    {"max-attempts", "N", "attempts per flight [-] in [1, 100] before an infrastructure error (default 3)"},
    {"flight-time-limit", "S", "wall-time limit per flight [s] (default 0: none)"},
    {"no-progress", nullptr, "print no progress lines"},
    {"force", nullptr, "start over in a non-empty DIR (removes only what Ridgeline wrote there)"},
    {"until-decided", nullptr,
     "fly batches until every gate is PASS or FAIL under its sequential test, or the cap (exit 0 pass, 1 fail, "
     "2 undecided)"},
    {"batch", "B", "--until-decided: flights per variant between looks [-] (default 10, or the cap if smaller)"},
    {"max-flights", "N", "--until-decided: cap on flights per variant [-] (default: the spec's flights)"},
    {"gates", "FILE", "--until-decided: gates file (default: the spec's gates)"},
};

}  // namespace

const CommandSpec kRunSpec{
    "run", "SPEC --out DIR [options]",
    "Fly every flight of every variant in parallel; write sealed records, manifest.json and summary.json.\n"
    "One process writes a directory at a time (DIR/.ridgeline.lock); a second is refused with exit 73.",
    kRunOptions, "ridgeline run campaigns/specs/carton_box.json --out out/carton_box --threads 2"};

int RunCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kRunSpec);
  const std::string spec_path = RequireOneSpec(line.positionals(), "run");
  const auto out = line.Value("out");
  if (!out) throw UsageError("run needs --out DIR");
  campaigns::RunOptions options;
  options.output_directory = *out;
  options.threads = static_cast<int>(line.Integer("threads", 0, 1, 1024));
  options.flights = static_cast<int>(line.Integer("flights", 0, 1, campaigns::CampaignSpec::kMaxFlights));
  if (const auto variants = line.Value("variants")) options.variants = SplitComma(*variants);
  options.force = line.Has("force");
  options.resume = line.Has("resume");
  options.dry_run = line.Has("dry-run");
  options.max_attempts = static_cast<int>(line.Integer("max-attempts", 3, 1, 100));
  options.flight_wall_time_limit_s = static_cast<double>(line.Integer("flight-time-limit", 0, 0, 1'000'000));
  options.progress = !line.Has("no-progress");
  options.shard = ShardFromCommandLine(line);
  UntilFlags until;
  until.enabled = line.Has("until-decided");
  until.batch = line.Integer("batch", 0, 0, campaigns::CampaignSpec::kMaxFlights);
  until.max_flights = line.Integer("max-flights", 0, 0, campaigns::CampaignSpec::kMaxFlights);
  if (until.enabled) {
    const bool sharded = line.Value("shard") || line.Value("shard-count");
    if (line.Value("flights") && !sharded) {
      return Refuse("--until-decided excludes --flights (it flies until decided or --max-flights)");
    }
    if (sharded && !line.Value("flights")) {
      return Refuse(
          "--until-decided with --shard flies one look of the plan: give --flights N (a shard cannot "
          "decide alone; docs/distributed.md#until-decided-batch-by-batch)");
    }
    if (options.dry_run) return Refuse("--until-decided excludes --dry-run");
    if (line.Value("batch") && until.batch == 0)
      return Refuse("--batch must be >= 1 (flights per variant between looks)");
    if (line.Value("max-flights") && until.max_flights == 0) return Refuse("--max-flights must be >= 1");
    if (until.batch > 0 && until.max_flights > 0 && until.max_flights < until.batch) {
      return Refuse("--max-flights " + std::to_string(until.max_flights) + " is below --batch " +
                    std::to_string(until.batch) + " (the cap must allow one batch)");
    }
  } else if (line.Value("batch") || line.Value("max-flights") || line.Value("gates")) {
    return Refuse("--batch, --max-flights and --gates need --until-decided");
  }
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  const StopRequest stop;  // restores the default handlers when the command returns
  options.stop = StopRequest::flag();
  if (until.enabled) {
    try {
      const int code = RunUntilDecidedCommand(spec, spec_path, options, until, line.Value("gates"));
      return code;
    } catch (const std::invalid_argument& error) {
      throw UsageError(error.what());
    } catch (const campaigns::SpecError&) {
      throw;
    } catch (const std::runtime_error& error) {
      std::cerr << "ridgeline: " << error.what() << "\n";
      return kExitCannotCreate;
    }
  }
  campaigns::CampaignRunSummary run;
  try {
    run = campaigns::RunCampaign(spec, options);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  } catch (const campaigns::SpecError&) {
    throw;  // an input problem: exit 65
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  if (options.dry_run) {
    std::cout << "campaign " << spec.name << ": dry run, drawn parameters of " << run.flights_per_variant
              << " flights in " << *out << "/parameters.csv (" << run.invalid_parameter_sets
              << " flight/variant pairs with an invalid drawn scenario, " << run.leaving_tracks
              << " whose track leaves the world)\n";
    if (!run.leaving_tracks_warning.empty()) std::cout << run.leaving_tracks_warning << "\n";
    return 0;
  }
  std::cout << "campaign " << spec.name << ": ";
  if (run.infrastructure_errors > 0) {
    std::cout << run.infrastructure_errors << " flights did not fly (infrastructure errors: no evidence, no gate on "
              << "their variants can pass); ";
  }
  std::cout << run.flights_flown << " flights flown";
  if (run.flights_resumed > 0) std::cout << ", " << run.flights_resumed << " kept from before";
  std::cout << " (" << run.variants << " variants x " << run.flights_per_variant << " flights";
  if (options.shard.count > 1) std::cout << ", shard " << options.shard.index << "/" << options.shard.count;
  std::cout << "), " << run.crashed << " crashed, " << run.diverged << " diverged, " << run.left_world
            << " left the world, " << run.infrastructure_errors << " infrastructure errors\n";
  if (run.interrupted) {
    std::cout << "interrupted: finished flights are kept; continue with: ridgeline run " << spec_path << " --out "
              << *out << " --resume\n";
    return kExitInterrupted;
  }
  for (const auto& [name, variant] : run.summary["variants"].items()) {
    const nlohmann::json& adjustment = variant["adjustment_time_s"];
    std::cout << "  " << name << ": adjustment time " << Number(adjustment["min"]) << " .. "
              << Number(adjustment["max"]) << " s (mean " << Number(adjustment["mean"]) << ", " << variant["events"]
              << " events, " << variant["unsettled_events"] << " unsettled), min clearance "
              << Number(variant["min_clearance_m"]["min"]) << " m\n";
  }
  std::cout << "records and summary: " << *out << "/summary.json\n";
  if (run.infrastructure_errors > 0) {
    std::cerr << "ridgeline: " << run.infrastructure_errors << " flights ended in an infrastructure error (their "
              << "records say why: /result/error)\n";
    return kExitInternal;
  }
  return 0;
}

}  // namespace ridgeline::cli
