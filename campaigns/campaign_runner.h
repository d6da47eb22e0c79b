#pragma once
/// @file
/// Flies every (variant, flight) of a campaign in parallel on TBB, storing
/// one sealed record per flight (campaigns/record_store.h).
///
/// Output directory layout (docs/campaigns.md):
///   manifest.json                  resolved spec, spec hash, input files' content hashes, seed, counts, version, git
///   revision flights/<variant>/<index>.json one record per flight (index zero-padded to 6) summary.json per-variant
///   aggregates, written once every flight is stored parameters.csv                 --dry-run only: every flight's
///   drawn parameters
/// Flight k of every variant uses the streams of (campaign seed, k), so
/// variants fly the same dispersed scenarios and noise (common random
/// numbers) and no file depends on the thread count, completion order,
/// shard split or interruptions (--resume).

#include <atomic>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/campaign_spec.h"
#include "results/flight_record.h"
#include "results/flight_trace.h"
#include "results/gates.h"
#include "sim/flight_step_sink.h"
#include "sim/flight_summary.h"

namespace ridgeline::campaigns {

/// A deterministic subset of flights: those with flight mod count == index.
struct ShardSpec {
  int index = 0;  ///< This shard, 0..count-1.
  int count = 1;  ///< Number of shards (1 = unsharded).
  bool Contains(int flight) const { return flight % count == index; }
};

struct RunOptions {
  std::string output_directory;           ///< Created if missing.
  int threads = 0;                        ///< Worker threads; 0 = all cores.
  int flights = 0;                        ///< Flights per variant; 0 = the spec's count.
  std::vector<std::string> variants;      ///< Variants to fly; empty = all.
  bool force = false;                     ///< Start over in a directory that holds files.
  bool resume = false;                    ///< Continue the campaign already in the directory.
  bool dry_run = false;                   ///< Write manifest.json and parameters.csv only; fly nothing.
  ShardSpec shard;                        ///< Which flights this process flies.
  int max_attempts = 3;                   ///< Attempts at a transient fault before an infrastructure error is recorded.
  double flight_wall_time_limit_s = 0.0;  ///< Per-attempt wall-clock limit [s]; 0 = none.
  const std::atomic<bool>* stop = nullptr;  ///< When set true, no new flight starts (Ctrl-C).
  bool progress = false;                    ///< Report progress on stderr (bar on a terminal, lines otherwise).
  /// --until-decided (campaigns/until_decided.h): the plan the manifest
  /// records as "until_decided" (batch, max_flights, gates); null = a fixed
  /// run. When set, --resume also continues a directory holding this run
  /// with fewer flights per variant (its manifest is rewritten to `flights`;
  /// its records are kept).
  nlohmann::json until_decided;
};

struct CampaignRunSummary {
  int flights_per_variant = 0;
  int variants = 0;
  int flights_flown = 0;    ///< Records written by this run.
  int flights_resumed = 0;  ///< Records already present (--resume) and kept.
  int crashed = 0;          ///< Over every stored record of this shard.
  int diverged = 0;
  int left_world = 0;  ///< Flights that left their world's flyable region.
  int infrastructure_errors = 0;
  int invalid_parameter_sets = 0;      ///< --dry-run: (flight, variant) pairs whose drawn scenario is invalid.
  int leaving_tracks = 0;              ///< --dry-run: (flight, variant) pairs whose planned track leaves the world.
  std::string leaving_tracks_warning;  ///< --dry-run: their warning (sim::LeavingTracks::Warning); "" when none.
  bool interrupted = false;            ///< Stopped by `stop`; summary.json not written.
  nlohmann::json summary;              ///< Content of summary.json.
};

/// Runs the campaign.
/// @throws std::invalid_argument for an unknown variant or a bad option;
///         SpecError when --resume finds an input file changed since the
///         directory's run; std::runtime_error when the output directory is
///         unusable or holds a different campaign. All are raised before any
///         file is written.
CampaignRunSummary RunCampaign(const CampaignSpec& spec, const RunOptions& options);

/// The record format this build writes and resumes (manifest.json "format";
/// docs/campaigns.md lists what each format changed).
inline constexpr const char* kRecordFormat = "ridgeline-campaign-6";

/// The manifest.json content of a run of `spec` with `flights` flights per
/// variant of `variants`, for `shard` ("shard" key only when count > 1).
/// `until_decided` (null for a fixed run) is the manifest's "until_decided" plan.
nlohmann::json MakeManifest(const CampaignSpec& spec, int flights, const std::vector<std::string>& variants,
                            const ShardSpec& shard, bool dry_run, const nlohmann::json& until_decided = nullptr);

/// Flies flight `index` of `variant` and returns its record (unsealed). A
/// transient fault (sim::FlightDeadlineExceeded, std::bad_alloc) is retried up to
/// `max_attempts` times, then recorded as outcome kInfrastructureError with
/// its error and attempts;
/// any other exception, and an invalid drawn scenario, is recorded the same
/// way at once (it would recur). `trace` (optional) receives the
/// full-rate trace of the last attempt; `step_sink` (optional) every step of
/// every attempt as it flies (FlightOptions::step_sink).
results::FlightRecord FlyRecord(const CampaignSpec& spec, const VariantSpec& variant, int index, int max_attempts = 3,
                                double wall_time_limit_s = 0.0, results::FlightTrace* trace = nullptr,
                                sim::FlightStepSink* step_sink = nullptr);

/// Flies flight `index` of `variant` at the dispersion values `parameters`
/// (one per dispersion path, e.g. DrawParameters with some values replaced)
/// with the noise streams of (spec seed, index), as FlyRecord does, and
/// returns its record (unsealed) with its margins (results/flight_margins.h)
/// and the log-density of `parameters` under the spec's nominal law
/// (DispersionLogDensity). `set_paths` (recorded as "set") names the paths
/// whose values were given rather than drawn: replay takes those from the
/// record. The values are not checked against their laws here
/// (DispersionSupportProblem).
/// @throws SpecError when the spec's gates do not parse.
results::FlightRecord FlyRecordAt(const CampaignSpec& spec, const VariantSpec& variant, int index,
                                  const nlohmann::json& parameters, const std::vector<std::string>& set_paths,
                                  int max_attempts = 3, double wall_time_limit_s = 0.0,
                                  results::FlightTrace* trace = nullptr, sim::FlightStepSink* step_sink = nullptr);

/// FlyRecordAt at the dispersion values DispersionsAtCoordinates(spec's
/// dispersions, correlations, `u`, index) (`u`: one coordinate in (0, 1) per
/// DesignFactors entry); every factor is recorded as set.
results::FlightRecord FlyRecordAtCoordinates(const CampaignSpec& spec, const VariantSpec& variant, int index,
                                             const std::vector<double>& u);

/// The margins (results/flight_margins.h) of a flight of `variant` of `spec`
/// that ended with `summary`.
/// @throws SpecError when the spec's gates do not parse.
std::map<std::string, double> FlightMarginsOf(const CampaignSpec& spec, const std::string& variant,
                                              const sim::FlightSummary& summary);

/// The spec's gates (results/gates.h; none when it has no "gates").
/// @throws SpecError naming the spec and the JSON path of a gate that does not parse.
std::vector<results::GateSpec> SpecGates(const CampaignSpec& spec);

/// Streaming aggregate of one variant's records for summary.json: outcome
/// counts over every flight (diverged ones also by reason); clearance and
/// adjustment-time ranges over flights that completed or crashed only.
class VariantSummaryAccumulator {
 public:
  void Add(const results::FlightRecord& record);
  nlohmann::json ToJson() const;

 private:
  struct Range {
    long count = 0;
    double min = 0.0, max = 0.0, sum = 0.0;
    void Add(double value);
    nlohmann::json ToJson() const;
  };
  long flights_ = 0, completed_ = 0, crashed_ = 0, diverged_ = 0, left_world_ = 0, errors_ = 0, events_ = 0,
       unsettled_ = 0;
  Range adjustment_all_, adjustment_up_, adjustment_down_, min_clearance_;
  std::map<std::string, long> divergence_reasons_;  ///< Diverged flights by reason (divergence_monitor.h).
};

/// summary.json of the campaign directory `directory`, streaming its records.
nlohmann::json SummariseDirectory(const std::string& directory);

}  // namespace ridgeline::campaigns
