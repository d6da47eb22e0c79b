#pragma once
/// @file
/// `ridgeline run --until-decided`: flies a campaign in batches of flights
/// per variant (flight indices continuing, so its records equal a fixed run
/// of the same size) until every gate is PASS or FAIL under the sequential
/// tests of results/sequential_gates.h, or the cap (docs/campaigns.md#until-decided).

#include <string>
#include <vector>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "results/gates.h"
#include "results/sequential_gates.h"

namespace ridgeline::campaigns {

/// Why an until-decided run stopped.
enum class StopReason {
  kDecided,      ///< Every gate on every variant is PASS or FAIL.
  kCap,          ///< The cap was flown and some gate is still undecided (INCONCLUSIVE).
  kNoEvidence,   ///< Some flight is no evidence (did not fly, left its world): no gate on its variant can pass.
  kInterrupted,  ///< Stopped by RunOptions::stop; no decision.
};
const char* StopReasonName(StopReason reason);

struct UntilDecidedOptions {
  int batch = 10;                        ///< Flights per variant between looks [-], >= 1.
  int max_flights = 0;                   ///< Cap on flights per variant [-], >= batch.
  std::vector<results::GateSpec> gates;  ///< Gates to decide (at least one).
  nlohmann::json gates_json;             ///< The gates as given (recorded in the manifest's plan).
};

struct UntilDecidedSummary {
  StopReason reason = StopReason::kInterrupted;
  int flights_per_variant = 0;  ///< Flights per variant in the directory at the stop.
  int batches = 0;              ///< Batches this process flew or completed.
  int flights_flown = 0;        ///< Records written by this process.
  int flights_resumed = 0;      ///< Records kept from before (--resume).
  CampaignRunSummary last;      ///< The last batch's run (its summary.json content, outcome counts).
  std::vector<results::SequentialGateResult> gates;  ///< Sequential verdicts at the stop (empty when interrupted).
};

/// One shard's share of look `options.flights` of an until-decided run
/// (docs/distributed.md#until-decided-batch-by-batch): flies this shard's missing flights
/// below that count into its directory (growing a directory of an earlier
/// look of the same plan), decides nothing; `ridgeline gate` on the merged
/// shards decides. `options.flights` must be a look of the plan
/// (min(j batch, max_flights)).
/// @throws std::invalid_argument for a bad plan or a count that is no look.
CampaignRunSummary RunUntilDecidedShard(const CampaignSpec& spec, RunOptions options, const UntilDecidedOptions& until);

/// The manifest's "until_decided" plan of `until`.
nlohmann::json PlanJson(const UntilDecidedOptions& until);

/// Runs `spec` until decided. `options.flights`, `options.shard` and
/// `options.dry_run` must be unset; `options.resume` continues a killed
/// until-decided run of the same plan to the same decision and records.
/// Writes summary.json with "until_decided": plan, stop reason, flights per
/// variant, and the gates' sequential verdicts.
/// @throws std::invalid_argument for a bad plan; results::InputError for a
///         bad gate; as RunCampaign otherwise.
UntilDecidedSummary RunUntilDecided(const CampaignSpec& spec, RunOptions options, const UntilDecidedOptions& until);

}  // namespace ridgeline::campaigns
