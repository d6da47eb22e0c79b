#include "campaigns/until_decided.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "campaigns/atomic_file.h"
#include "campaigns/record_store.h"
#include "results/flight_table_loader.h"
#include "results/json_input.h"

namespace ridgeline::campaigns {
namespace fs = std::filesystem;
namespace {

/// Flights per variant an until-decided run left in `directory` (its
/// manifest's count), or 0 when there is none to read.
int FlightsInDirectory(const fs::path& directory) {
  std::error_code error;
  if (!fs::exists(directory / "manifest.json", error)) return 0;
  try {
    const nlohmann::json manifest = results::ParseJson(ReadWholeFile(directory / "manifest.json"));
    if (manifest.is_object() && manifest.contains("flights_per_variant") &&
        manifest["flights_per_variant"].is_number_integer()) {
      return manifest["flights_per_variant"].get<int>();
    }
  } catch (const std::exception&) {
  }
  return 0;  // RunCampaign refuses what it cannot resume
}

bool Decided(const std::vector<results::SequentialGateResult>& gates) {
  return std::all_of(gates.begin(), gates.end(), [](const results::SequentialGateResult& gate) {
    return gate.result.verdict != results::Verdict::kInconclusive;
  });
}

}  // namespace

const char* StopReasonName(StopReason reason) {
  switch (reason) {
    case StopReason::kDecided:
      return "decided";
    case StopReason::kCap:
      return "cap";
    case StopReason::kNoEvidence:
      return "no_evidence";
    case StopReason::kInterrupted:
      return "interrupted";
  }
  return "?";
}

namespace {
void CheckPlan(const UntilDecidedOptions& until) {
  if (until.batch < 1) throw std::invalid_argument("--batch must be >= 1");
  if (until.max_flights < until.batch || until.max_flights > CampaignSpec::kMaxFlights) {
    throw std::invalid_argument("--max-flights must be in [--batch, " + std::to_string(CampaignSpec::kMaxFlights) +
                                "]");
  }
  if (until.gates.empty()) throw std::invalid_argument("--until-decided needs at least one gate");
  for (const results::GateSpec& gate : until.gates) {
    if (gate.statistic == "rate") results::RateGateBounds(gate);  // throws for a gate without indifference region
  }
}
}  // namespace

nlohmann::json PlanJson(const UntilDecidedOptions& until) {
  return {{"batch", until.batch}, {"max_flights", until.max_flights}, {"gates", until.gates_json}};
}

CampaignRunSummary RunUntilDecidedShard(const CampaignSpec& spec, RunOptions options,
                                        const UntilDecidedOptions& until) {
  CheckPlan(until);
  const results::SequentialPlan plan{until.batch, until.max_flights};
  const long look = plan.LooksAt(options.flights);
  if (options.flights < 1 || plan.LookFlights(std::max(1L, look)) != options.flights) {
    throw std::invalid_argument("--flights " + std::to_string(options.flights) + " is no look of the plan (" +
                                "a multiple of --batch " + std::to_string(until.batch) + " below --max-flights " +
                                std::to_string(until.max_flights) + ", or --max-flights)");
  }
  if (options.dry_run) throw std::invalid_argument("--until-decided excludes --dry-run");
  options.until_decided = PlanJson(until);
  if (!options.force) options.resume = true;  // a shard grows its directory look by look
  return RunCampaign(spec, options);
}

UntilDecidedSummary RunUntilDecided(const CampaignSpec& spec, RunOptions options, const UntilDecidedOptions& until) {
  CheckPlan(until);
  if (options.flights != 0 || options.shard.count != 1 || options.dry_run) {
    throw std::invalid_argument("--until-decided excludes --flights, --shard and --dry-run");
  }
  const results::SequentialPlan plan{until.batch, until.max_flights};
  options.until_decided = PlanJson(until);

  UntilDecidedSummary summary;
  // A resumed run first completes the batch it was flying (the manifest's count).
  int flights = options.resume ? FlightsInDirectory(options.output_directory) : 0;
  if (flights < until.batch) flights = until.batch;
  const fs::path root(options.output_directory);
  while (true) {
    options.flights = flights;
    summary.last = RunCampaign(spec, options);
    options.resume = true;
    options.force = false;
    ++summary.batches;
    summary.flights_flown += summary.last.flights_flown;
    // Kept from before this invocation: what the first call resumed (later
    // calls resume this invocation's own earlier batches).
    if (summary.batches == 1) summary.flights_resumed = summary.last.flights_resumed;
    summary.flights_per_variant = flights;
    if (summary.last.interrupted) {
      summary.reason = StopReason::kInterrupted;
      return summary;
    }
    const results::FlightTable table = results::LoadFlightTable(root.string());
    summary.gates = results::EvaluateSequentialGates(table, until.gates, plan);
    const bool no_evidence =
        std::any_of(summary.gates.begin(), summary.gates.end(),
                    [](const results::SequentialGateResult& gate) { return gate.result.not_flown > 0; });
    if (Decided(summary.gates)) {
      summary.reason = StopReason::kDecided;
    } else if (no_evidence) {
      summary.reason = StopReason::kNoEvidence;
    } else if (flights >= until.max_flights) {
      summary.reason = StopReason::kCap;
    } else {
      flights = static_cast<int>(plan.LookFlights(plan.LooksAt(flights) + 1));
      continue;
    }
    break;
  }
  nlohmann::json record = summary.last.summary;
  record["until_decided"] = {{"batch", until.batch},
                             {"max_flights", until.max_flights},
                             {"stop_reason", StopReasonName(summary.reason)},
                             {"flights_per_variant", summary.flights_per_variant},
                             {"looks", plan.LooksAt(summary.flights_per_variant)},
                             {"gates", results::ToJson(summary.gates)}};
  summary.last.summary = record;
  WriteFileAtomically((root / "summary.json").string(), record.dump(2) + "\n");
  return summary;
}

}  // namespace ridgeline::campaigns
