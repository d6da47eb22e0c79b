#include "cli/commands.h"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <stdexcept>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/shard_selection.h"
#include "cli/command_line.h"
#include "results/number_format.h"

namespace ridgeline::cli {
namespace {

std::atomic<bool> stop_requested{false};

extern "C" void RequestStop(int signal_number) {
  stop_requested.store(true);
  std::signal(signal_number, SIG_DFL);  // a second Ctrl-C kills at once
}

/// A JSON number rounded for reading; "-" when it is null (no value).
std::string Number(const nlohmann::json& value) {
  return value.is_number() ? results::FormatDecimals(value.get<double>()) : "-";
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
    {"shard-count", "N", "shards [-]; the index from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX"},
    {"max-attempts", "N", "attempts per flight [-] in [1, 100] before an infrastructure error (default 3)"},
    {"flight-time-limit", "S", "wall-time limit per flight [s] (default 0: none)"},
    {"no-progress", nullptr, "print no progress lines"},
    {"force", nullptr, "start over in a non-empty DIR (removes only what Ridgeline wrote there)"},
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
  try {
    options.shard =
        campaigns::SelectShard(line.Value("shard"), static_cast<int>(line.Integer("shard-count", 0, 1, 1'000'000)),
                               campaigns::ProcessEnvironment);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  options.stop = &stop_requested;
  std::signal(SIGINT, RequestStop);
  std::signal(SIGTERM, RequestStop);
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
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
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
