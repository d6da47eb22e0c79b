#pragma once
/// @file
/// `ridgeline estimate` and `ridgeline search`: rare-event estimation and
/// falsification on flights (docs/rare-events.md#on-flights).
///
/// The estimators of results/ work in standard normal space: a point z in
/// R^d, d = DesignFactors(spec.dispersions).size(), is flown as flight k (the
/// estimator's sample index) of one variant at the dispersion values
/// DispersionsAtCoordinates(u), u_i = Phi(z_i), with the noise streams of
/// (spec seed, k). Its margin is the record's margin of the requirement R
/// (results/flight_margins.h); a flight that is no evidence (did not fly,
/// left its world: margin null) is told -inf, a failure. Each batch is flown
/// in parallel on TBB and written as ordinary records
/// (DIR/flights/<variant>/<k>.json, replayable with `replay`); the estimate
/// depends only on (spec, variant, requirement, options), not on threads, on
/// a resume, which takes the margins of the records present, or on a shard
/// split.
///
/// Shards (RareEventRunOptions::shard, I of N) share one directory: shard I
/// flies the flights k = I (mod N) of every batch and reads the others'
/// records as they appear. Every shard then holds every margin of the batch
/// and computes the same next batch, so each writes the same records,
/// manifest and estimate.json. A shard that sees no new record of the others
/// for shard_wait_s flies the missing flights itself (a flight's record is
/// the same bytes whoever flies it), so a lost shard delays the run but does
/// not stop it.

#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "results/rare_event_estimate.h"

namespace ridgeline::campaigns {

/// What a rare-event run does.
enum class RareEventMethod {
  kImportance,    ///< estimate: cross-entropy adaptive importance sampling (results/importance_sampling.h).
  kSubset,        ///< estimate: subset simulation (results/subset_simulation.h).
  kCrossEntropy,  ///< search: the cross-entropy method minimising the margin (level floor -inf).
  kCmaEs,         ///< search: CMA-ES minimising the margin (results/cma_es_search.h).
};
const char* RareEventMethodName(RareEventMethod method);
/// True for the search methods (`ridgeline search`).
bool IsSearchMethod(RareEventMethod method);

struct RareEventRunOptions {
  RareEventMethod method = RareEventMethod::kImportance;
  std::string variant;      ///< The variant flown (one).
  std::string requirement;  ///< Margin name: "crash", "diverged", "floor_breach" or a spec gate's name.
  std::string output_directory;
  long budget = 10'000;      ///< Flights at most [-], >= batch.
  double target_cov = 0.2;   ///< estimate: stop at this CoV [-], >= 0 (0 = spend the budget); search: unused.
  long batch = 0;            ///< Flights per stage or level [-]; 0 = the method's default (RareEventDefaultBatch).
  double confidence = 0.95;  ///< Two-sided confidence of the interval [-], (0, 1).
  int threads = 0;           ///< 0 = all cores.
  bool resume = false;       ///< Keep the records of a killed run of the same plan.
  bool force = false;        ///< Start over in a directory holding another run.
  bool progress = false;     ///< Progress lines on stderr.
  const std::atomic<bool>* stop = nullptr;  ///< When set, stop after the flights in flight.
  ShardSpec shard;                          ///< This process's shard of a shared directory (0 of 1: unsharded).
  /// Sharded: how long a shard waits for another shard's next record before
  /// flying the missing flights of the batch itself [s], > 0.
  double shard_wait_s = 600.0;
};

/// Default flights per stage: 1000 (importance, subset), 50 (cross-entropy search), CMA-ES's
/// lambda = 4 + floor(3 ln d) for d factors.
long RareEventDefaultBatch(RareEventMethod method, int factors);

/// One flight of a rare-event run.
struct RareEventFlight {
  long flight = 0;
  double margin = 0.0;  ///< Of the requirement [its unit]; -inf for a flight that is no evidence.
  /// Log-density of its dispersion values under the spec's nominal law [-] (the record's log_density).
  std::optional<double> log_density;
  double reliability_index = 0.0;  ///< |z|, its distance from the nominal in standard normal space [-].
};

struct RareEventRunSummary {
  results::RareEventEstimate estimate;
  long flights = 0;              ///< Flights in the run (records in DIR).
  long flights_flown = 0;        ///< Of them, flown by this process.
  long flights_resumed = 0;      ///< Of them, kept from before (--resume).
  long flights_from_shards = 0;  ///< Of them, flown by other shards.
  long not_evidence = 0;         ///< Flights that are no evidence, counted as failures.
  /// Index of the first failing flight in flight order; nullopt when none failed.
  std::optional<long> first_failure;
  std::vector<RareEventFlight> lowest;  ///< The lowest margins, ascending (at most 10).
  /// The failing flight with the highest nominal log-density; nullopt when none failed.
  std::optional<RareEventFlight> most_likely_failure;
  bool interrupted = false;  ///< Stopped by `stop`; estimate.json not written.
  nlohmann::json result;     ///< Content of DIR/estimate.json.
};

/// The margin names `spec` defines for `variant` (the failure modes and
/// its gates), in order.
/// @throws SpecError when the spec's gates do not parse.
std::vector<std::string> RequirementNames(const CampaignSpec& spec, const std::string& variant);

/// The manifest's "rare_event" plan of `options` (options.batch as given: RunRareEvent resolves it first).
nlohmann::json RareEventPlanJson(const RareEventRunOptions& options);

/// Runs the estimate or search and writes DIR/manifest.json (with the plan
/// under "rare_event"), the records and DIR/estimate.json.
/// A shard (options.shard.count > 1) joins the run in the directory when its
/// manifest is this plan's, starts it when the directory is empty, and
/// takes the lock file `.ridgeline.lock.shard-I`.
/// @throws std::invalid_argument for an unknown variant or requirement, a
///         spec without dispersions, options out of range, or --force with
///         a shard;
///         std::runtime_error for an unusable output directory, one holding
///         another run (without --force) or a record of another run. All but
///         the last are raised before any file is written.
RareEventRunSummary RunRareEvent(const CampaignSpec& spec, const RareEventRunOptions& options);

/// Reads DIR/estimate.json of a finished run.
/// @throws std::runtime_error naming the file when missing or malformed.
nlohmann::json ReadRareEventResult(const std::string& directory);

/// The RareEventEstimate written under "estimate" in estimate.json.
/// @throws std::runtime_error when a field is missing or of the wrong type.
results::RareEventEstimate RareEventEstimateFromJson(const nlohmann::json& node);
nlohmann::json RareEventEstimateToJson(const results::RareEventEstimate& estimate);

}  // namespace ridgeline::campaigns
