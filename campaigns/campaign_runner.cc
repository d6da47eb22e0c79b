#include "campaigns/campaign_runner.h"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <stdexcept>

#include "campaigns/atomic_file.h"
#include "campaigns/directory_lock.h"
#include "campaigns/input_files.h"
#include "campaigns/progress_reporter.h"
#include "campaigns/record_store.h"
#include "campaigns/version.h"
#include "results/flight_margins.h"
#include "results/flight_outcome.h"
#include "results/flight_record.h"
#include "results/flight_table_loader.h"
#include "results/gates.h"
#include "results/json_input.h"
#include "sim/flight_deadline.h"
#include "sim/flight_simulation.h"
#include "sim/world_extent.h"

namespace ridgeline::campaigns {
namespace fs = std::filesystem;
namespace {

/// `record`'s result: `summary` (outcome typed, the rest as sim::SummaryToJson writes it).
void SetResult(results::FlightRecord& record, const sim::FlightSummary& summary) {
  nlohmann::json json = sim::SummaryToJson(summary);
  json.erase("outcome");
  record.outcome = summary.outcome;
  record.summary = json.get<nlohmann::json::object_t>();
}

/// `record`'s result for a flight that did not fly: the summary of no flight,
/// outcome infrastructure_error, why and after how many attempts.
void SetNotFlown(results::FlightRecord& record, const std::string& message, int attempts) {
  SetResult(record, sim::FlightSummary{});
  record.outcome = results::FlightOutcome::kInfrastructureError;
  record.summary["crashed"] = false;
  record.error = message;
  record.attempts = attempts;
}

/// `record`'s margins (results/flight_margins.h) from `summary`, the flight
/// it flew (nullptr when it did not fly: every margin NaN).
void SetMargins(results::FlightRecord& record, const std::vector<results::GateSpec>& gates, const CampaignSpec& spec,
                const sim::FlightSummary* summary) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const VariantSpec* variant = spec.FindVariant(record.variant);
  const nlohmann::json& scenario = variant != nullptr ? variant->scenario_json : spec.scenario_json;
  const double floor = scenario.value(nlohmann::json::json_pointer("/metrics/floor_clearance_m"), 1.0);
  const results::FlightRow row = results::FlightRowFromRecord(record, "", results::FlightTableOptions{floor, true});
  results::MarginInputs inputs;
  inputs.crash_margin_m = summary != nullptr ? summary->crash_margin_m : kNaN;
  inputs.divergence_margin = summary != nullptr ? summary->divergence_margin : kNaN;
  inputs.floor_clearance_m = floor;
  record.margins = results::FlightMargins(row, inputs, gates);
}

/// Removes temporary files a killed run left behind in `directory`.
void RemoveStaleTemporaries(const fs::path& directory) {
  std::error_code error;
  if (!fs::is_directory(directory, error)) return;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, error)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(entry.path(), error);
  }
}

}  // namespace

nlohmann::json MakeManifest(const CampaignSpec& spec, int flights, const std::vector<std::string>& variants,
                            const ShardSpec& shard, bool dry_run, const nlohmann::json& until_decided) {
  nlohmann::json manifest;
  const nlohmann::json resolved = spec.ToResolvedJson();
  manifest["format"] = kRecordFormat;
  manifest["ridgeline_version"] = kVersion;
  manifest["git_revision"] = kGitRevision;
  manifest["campaign"] = spec.name;
  manifest["seed"] = spec.seed;
  manifest["spec_hash"] = ContentHash(resolved.dump());
  manifest["inputs"] = InputsToJson(spec.inputs);
  manifest["flights_per_variant"] = flights;
  manifest["variants"] = variants;
  manifest["counts"] = {{"variants", variants.size()},
                        {"flights_per_variant", flights},
                        {"records", variants.size() * static_cast<std::size_t>(flights)},
                        {"dispersions", spec.dispersions.size()}};
  if (shard.count > 1) manifest["shard"] = {{"index", shard.index}, {"count", shard.count}};
  if (dry_run) manifest["dry_run"] = true;
  if (!until_decided.is_null()) manifest["until_decided"] = until_decided;
  manifest["spec"] = resolved;
  return SealManifest(std::move(manifest));
}

std::vector<results::GateSpec> SpecGates(const CampaignSpec& spec) {
  if (spec.gates.is_null()) return {};
  try {
    return results::ParseGates(spec.gates, spec.source + " /gates");
  } catch (const results::InputError& error) {
    throw SpecError({error.what()});
  }
}

results::FlightRecord FlyRecord(const CampaignSpec& spec, const VariantSpec& variant, int index, int max_attempts,
                                double wall_time_limit_s, results::FlightTrace* trace, sim::FlightStepSink* step_sink) {
  nlohmann::json parameters;
  try {
    parameters = DrawParameters(spec, index);
  } catch (const std::exception& error) {
    results::FlightRecord record;
    record.campaign = spec.name;
    record.variant = variant.name;
    record.flight = index;
    record.seed = spec.seed;
    SetNotFlown(record, std::string("drawing the parameters failed: ") + error.what(), 1);
    SetMargins(record, SpecGates(spec), spec, nullptr);
    return record;
  }
  return FlyRecordAt(spec, variant, index, parameters, {}, max_attempts, wall_time_limit_s, trace, step_sink);
}

results::FlightRecord FlyRecordAt(const CampaignSpec& spec, const VariantSpec& variant, int index,
                                  const nlohmann::json& parameters, const std::vector<std::string>& set_paths,
                                  int max_attempts, double wall_time_limit_s, results::FlightTrace* trace,
                                  sim::FlightStepSink* step_sink) {
  const std::vector<results::GateSpec> gates = SpecGates(spec);
  results::FlightRecord record;
  record.campaign = spec.name;
  record.variant = variant.name;
  record.flight = index;
  record.seed = spec.seed;
  record.set_paths = set_paths;
  FlightSetup setup;
  try {
    setup = PrepareFlight(spec, variant, index, parameters);
  } catch (const std::exception& error) {
    SetNotFlown(record, std::string("drawing the parameters failed: ") + error.what(), 1);
    SetMargins(record, gates, spec, nullptr);
    return record;
  }
  record.parameters = setup.parameters.get<nlohmann::json::object_t>();
  record.log_density = DispersionLogDensity(spec.dispersions, spec.correlations, setup.parameters);
  if (std::isnan(*record.log_density)) record.log_density.reset();
  record.world_hash = WorldHash(setup.scenario_json["world"], spec.inputs);
  if (!setup.problems.empty()) {
    std::string message = "the drawn parameters make the scenario invalid:";
    for (const std::string& problem : setup.problems) message += " " + problem + ";";
    SetNotFlown(record, message, 1);
    SetMargins(record, gates, spec, nullptr);
    return record;
  }
  // Only a transient fault is tried again: the wall-clock limit (a loaded
  // machine) and memory exhaustion. Any other exception comes from the
  // flight's own deterministic inputs and would recur on every attempt.
  std::string last_error;
  const int attempts = std::max(1, max_attempts);
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    try {
      sim::FlightOptions options;
      options.wall_time_limit_s = wall_time_limit_s;
      options.step_sink = step_sink;
      const sim::FlightSummary summary =
          sim::FlyFlight(setup.scenario, sim::FlightSeed{spec.seed, static_cast<std::uint64_t>(index)}, trace, options);
      SetResult(record, summary);
      SetMargins(record, gates, spec, &summary);
      return record;
    } catch (const sim::FlightDeadlineExceeded& error) {
      last_error = error.what();
    } catch (const std::bad_alloc& error) {
      last_error = std::string("out of memory: ") + error.what();
    } catch (const std::exception& error) {
      SetNotFlown(record, error.what(), attempt);
      SetMargins(record, gates, spec, nullptr);
      return record;
    }
  }
  SetNotFlown(record, last_error, attempts);
  SetMargins(record, gates, spec, nullptr);
  return record;
}

std::map<std::string, double> FlightMarginsOf(const CampaignSpec& spec, const std::string& variant,
                                              const sim::FlightSummary& summary) {
  results::FlightRecord record;
  record.variant = variant;
  SetResult(record, summary);
  SetMargins(record, SpecGates(spec), spec, &summary);
  return *record.margins;
}

results::FlightRecord FlyRecordAtCoordinates(const CampaignSpec& spec, const VariantSpec& variant, int index,
                                             const std::vector<double>& u) {
  return FlyRecordAt(
      spec, variant, index,
      DispersionsAtCoordinates(spec.dispersions, spec.correlations, u, static_cast<std::uint64_t>(index)),
      DesignFactors(spec.dispersions));
}

void VariantSummaryAccumulator::Range::Add(double value) {
  if (count == 0) {
    min = max = value;
  } else {
    min = std::min(min, value);
    max = std::max(max, value);
  }
  sum += value;
  ++count;
}

nlohmann::json VariantSummaryAccumulator::Range::ToJson() const {
  if (count == 0) return {{"count", 0}, {"min", nullptr}, {"max", nullptr}, {"mean", nullptr}};
  return {{"count", count}, {"min", min}, {"max", max}, {"mean", sum / static_cast<double>(count)}};
}

void VariantSummaryAccumulator::Add(const results::FlightRecord& record) {
  using results::FlightOutcome;
  ++flights_;
  completed_ += record.outcome == FlightOutcome::kCompleted;
  crashed_ += record.outcome == FlightOutcome::kCrashed;
  diverged_ += record.outcome == FlightOutcome::kDiverged;
  left_world_ += record.outcome == FlightOutcome::kLeftWorld;
  errors_ += record.outcome == FlightOutcome::kInfrastructureError;
  if (record.outcome == FlightOutcome::kDiverged) ++divergence_reasons_[record.Divergence()];
  // Counted above; a diverged or unflown flight's numbers are no statistic.
  if (!results::IsEvidence(record.outcome) || record.outcome == FlightOutcome::kDiverged) return;
  if (const std::optional<double> clearance = record.MinClearance()) min_clearance_.Add(*clearance);
  for (const nlohmann::json& event : record.Events()) {
    ++events_;
    if (!event["settled"].get<bool>()) {
      ++unsettled_;
      continue;
    }
    const double time = event["adjustment_time_s"].get<double>();
    adjustment_all_.Add(time);
    (event["kind"] == "step_up" ? adjustment_up_ : adjustment_down_).Add(time);
  }
}

nlohmann::json VariantSummaryAccumulator::ToJson() const {
  nlohmann::json summary;
  summary["flights"] = flights_;
  summary["completed"] = completed_;
  summary["crashed"] = crashed_;
  summary["diverged"] = diverged_;
  summary["left_world"] = left_world_;
  summary["infrastructure_errors"] = errors_;
  summary["divergence_reasons"] = nlohmann::json::object();
  for (const auto& [reason, count] : divergence_reasons_) summary["divergence_reasons"][reason] = count;
  summary["events"] = events_;
  summary["unsettled_events"] = unsettled_;
  summary["adjustment_time_s"] = adjustment_all_.ToJson();
  summary["adjustment_time_step_up_s"] = adjustment_up_.ToJson();
  summary["adjustment_time_step_down_s"] = adjustment_down_.ToJson();
  summary["min_clearance_m"] = min_clearance_.ToJson();
  return summary;
}

nlohmann::json SummariseDirectory(const std::string& directory) {
  const RecordStore store(directory);
  nlohmann::json summary;
  summary["campaign"] = store.manifest()["campaign"];
  summary["seed"] = store.manifest()["seed"];
  summary["variants"] = nlohmann::json::object();
  for (const std::string& variant : store.variants()) {
    VariantSummaryAccumulator accumulator;
    for (int flight = store.shard_index(); flight < store.flights_per_variant(); flight += store.shard_count()) {
      if (const auto record = store.Read(variant, flight)) accumulator.Add(*record);
    }
    summary["variants"][variant] = accumulator.ToJson();
  }
  return summary;
}

CampaignRunSummary RunCampaign(const CampaignSpec& spec, const RunOptions& options) {
  std::vector<const VariantSpec*> variants;
  if (options.variants.empty()) {
    for (const VariantSpec& variant : spec.variants) variants.push_back(&variant);
  } else {
    for (const std::string& name : options.variants) {
      const VariantSpec* variant = spec.FindVariant(name);
      if (variant == nullptr) throw std::invalid_argument("unknown variant \"" + name + "\" in " + spec.source);
      if (std::find(variants.begin(), variants.end(), variant) == variants.end()) variants.push_back(variant);
    }
  }
  if (options.threads < 0) throw std::invalid_argument("--threads must be >= 0");
  SpecGates(spec);  // every record carries its gate margins: a gate that does not parse is refused now
  if (options.flights < 0 || options.flights > CampaignSpec::kMaxFlights) {
    throw std::invalid_argument("--flights must be in [1, " + std::to_string(CampaignSpec::kMaxFlights) + "]");
  }
  if (options.shard.count < 1 || options.shard.index < 0 || options.shard.index >= options.shard.count) {
    throw std::invalid_argument("--shard I/N needs 0 <= I < N");
  }
  if (options.resume && options.force) throw std::invalid_argument("--resume and --force exclude each other");
  const bool fixed_design = spec.design != SamplingDesign::kRandom && spec.design != SamplingDesign::kSobol;
  if (fixed_design && options.flights > 0 && options.flights != spec.flights) {
    throw std::invalid_argument("--flights " + std::to_string(options.flights) + ": design " +
                                std::string(EnumName(spec.design)) + " of " + spec.source + " is defined over its " +
                                std::to_string(spec.flights) + " declared flights; change \"flights\" in the spec");
  }
  const int flights = options.flights > 0 ? options.flights : spec.flights;
  std::vector<std::string> variant_names;
  variant_names.reserve(variants.size());
  for (const VariantSpec* variant : variants) variant_names.push_back(variant->name);
  const nlohmann::json& plan = options.until_decided;
  const nlohmann::json manifest = MakeManifest(spec, flights, variant_names, options.shard, options.dry_run, plan);
  const std::string manifest_text = manifest.dump(2) + "\n";

  const fs::path root(options.output_directory);
  std::error_code error;
  // One writer per directory, from before the first look at its content.
  CreateOutputDirectory(root);
  const DirectoryLock lock(root);
  const bool has_manifest = fs::exists(root / "manifest.json", error);
  // A run killed before its manifest was written left nothing to keep:
  // --resume of an absent or empty directory, or of one holding only the
  // temporary of that manifest's unfinished write, is a fresh start.
  const bool resume = options.resume && !(!has_manifest && HoldsNothingButLocksAndAManifestTemporary(root));
  bool extend = false;  // --until-decided: the directory holds this run with fewer flights
  if (options.resume && !resume) RemoveStaleTemporaries(root);
  if (fs::exists(root, error)) {
    if (!fs::is_directory(root, error)) throw std::runtime_error(root.string() + ": exists and is not a directory");
    if (resume) {
      if (!has_manifest) throw std::runtime_error(root.string() + ": nothing to resume (no manifest.json)");
      const std::string existing = ReadWholeFile(root / "manifest.json");
      nlohmann::json old_manifest;
      if (existing != manifest_text) {
        try {
          old_manifest = results::ParseJson(existing);
        } catch (const results::JsonInputError&) {
        }
        if (!plan.is_null() && old_manifest.is_object() && old_manifest.contains("flights_per_variant") &&
            old_manifest["flights_per_variant"].is_number_integer()) {
          const int old_flights = old_manifest["flights_per_variant"].get<int>();
          extend =
              old_flights >= 1 && old_flights < flights &&
              MakeManifest(spec, old_flights, variant_names, options.shard, options.dry_run, plan).dump(2) + "\n" ==
                  existing;
        }
      }
      if (existing != manifest_text && !extend) {
        if (old_manifest.is_object() && old_manifest.contains("inputs")) {
          std::vector<std::string> changed = ChangedInputs(old_manifest["inputs"], spec.inputs);
          if (!changed.empty()) {
            for (std::string& message : changed) {
              message =
                  spec.source + ": " + message + "; cannot resume " + root.string() + " (use --force to start over)";
            }
            throw SpecError(changed);
          }
        }
        std::string differing;
        for (const auto& [key, value] : manifest.items()) {
          if (key == results::kManifestChecksumKey) continue;
          if (!old_manifest.contains(key) || old_manifest[key] != value)
            differing += (differing.empty() ? "" : ", ") + key;
        }
        throw std::runtime_error(root.string() +
                                 ": cannot resume: its manifest.json differs from this run's in: " + differing +
                                 " (same spec, --flights, --variants and --shard, and the same build, "
                                 "are required; use --force to start over)");
      }
    } else if (!IsEmptyApartFromLock(root)) {
      if (!options.force) {
        throw std::runtime_error(root.string() +
                                 ": output directory is not empty (use --resume to continue the "
                                 "campaign in it or --force to start over)");
      }
      if (has_manifest) {
        // Start over: remove what an earlier run wrote (only Ridgeline's own files).
        fs::remove_all(root / "flights", error);
        fs::remove(root / "summary.json", error);
        fs::remove(root / "parameters.csv", error);
        fs::remove(root / "manifest.json", error);
        // And what gate, compare and report derived from it (stale now).
        for (const char* derived : {"gates.md", "gates.junit.xml", "comparison.json", "comparison.md"}) {
          fs::remove(root / derived, error);
        }
        for (const char* report_file : {"summary.json", "flights.csv", "report.html"}) {
          fs::remove(root / "report" / report_file, error);
        }
        fs::remove(root / "report", error);  // only if nothing else is in it
      }
    }
  }
  fs::create_directories(root, error);
  if (error) throw std::runtime_error(root.string() + ": cannot create: " + error.message());
  if (!resume || extend) WriteFileAtomically((root / "manifest.json").string(), manifest_text);

  CampaignRunSummary run;
  run.flights_per_variant = flights;
  run.variants = static_cast<int>(variants.size());
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  const ShardSpec shard = options.shard;
  const long shard_flights = flights > shard.index ? (flights - shard.index + shard.count - 1) / shard.count : 0;

  if (options.dry_run) {
    AtomicFileWriter csv((root / "parameters.csv").string());
    std::string header = "flight";
    for (const DispersionSpec& dispersion : spec.dispersions) header += "," + dispersion.path;
    csv.Write(header + ",invalid_variants,left_world_variants\n");
    sim::LeavingTracks leaving;
    for (long position = 0; position < shard_flights; ++position) {
      const int flight = shard.index + static_cast<int>(position) * shard.count;
      std::string row = std::to_string(flight);
      nlohmann::json parameters;
      std::string invalid;
      std::string left_world;
      try {
        parameters = DrawParameters(spec, flight);
        for (const DispersionSpec& dispersion : spec.dispersions) row += "," + parameters[dispersion.path].dump();
        for (const VariantSpec* variant : variants) {
          const FlightSetup setup = PrepareFlight(spec, *variant, flight, parameters);
          if (!setup.problems.empty()) {
            invalid += (invalid.empty() ? "" : ";") + variant->name;
            ++run.invalid_parameter_sets;
          } else if (sim::PlannedTrackExit(setup.scenario)) {
            left_world += (left_world.empty() ? "" : ";") + variant->name;
            leaving.Check(flight, flight, variant->name, setup.scenario);
          }
        }
      } catch (const std::exception& draw_error) {
        for (std::size_t i = 0; i < spec.dispersions.size(); ++i) row += ",";
        invalid = "draw failed";
        run.invalid_parameter_sets += static_cast<int>(variants.size());
      }
      csv.Write(row + "," + invalid + "," + left_world + "\n");
    }
    csv.Commit();
    run.leaving_tracks = static_cast<int>(leaving.count());
    run.leaving_tracks_warning = leaving.Warning("campaign " + spec.name);
    return run;
  }

  for (const VariantSpec* variant : variants) {
    fs::create_directories(root / "flights" / variant->name, error);
    if (error)
      throw std::runtime_error((root / "flights" / variant->name).string() + ": cannot create: " + error.message());
    RemoveStaleTemporaries(root / "flights" / variant->name);
  }

  // Jobs: all variants of one flight next to each other, flights of this shard ascending.
  const std::size_t variant_count = variants.size();
  const std::size_t total = variant_count * static_cast<std::size_t>(shard_flights);
  auto job_flight = [&](std::size_t job) { return shard.index + static_cast<int>(job / variant_count) * shard.count; };
  // Resume: keep every record that exists and verifies; anything else is flown again.
  std::vector<unsigned char> stored(total, 0);
  long already = 0;
  if (resume) {
    for (std::size_t job = 0; job < total; ++job) {
      const std::string& variant = variants[job % variant_count]->name;
      const fs::path path = results::RecordPath(root, variant, job_flight(job));
      if (!fs::exists(path, error)) continue;
      try {
        ReadRecordFile(root, variant, job_flight(job));
        stored[job] = 1;
        ++already;
      } catch (const RecordError&) {
        fs::remove(path, error);  // corrupt: fly again
      }
    }
  }
  run.flights_resumed = static_cast<int>(already);

  std::atomic<long> flown{0};
  {
    ProgressReporter progress(static_cast<long>(total), already, options.progress);
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, total, 1),
          [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t job = range.begin(); job != range.end(); ++job) {
              if (stored[job] != 0) continue;
              if (options.stop != nullptr && options.stop->load()) return;
              const VariantSpec& variant = *variants[job % variant_count];
              const int flight = job_flight(job);
              const results::FlightRecord record =
                  FlyRecord(spec, variant, flight, options.max_attempts, options.flight_wall_time_limit_s);
              WriteFileAtomically(results::RecordPath(root, variant.name, flight).string(),
                                  RecordFileText(SealRecord(record.ToJson())));
              flown.fetch_add(1);
              progress.FlightDone(record.outcome != results::FlightOutcome::kCompleted);
            }
          },
          tbb::simple_partitioner());
    });
    progress.Finish();
  }
  run.flights_flown = static_cast<int>(flown.load());
  run.interrupted = already + flown.load() < static_cast<long>(total);

  run.summary = SummariseDirectory(root.string());
  for (const auto& [name, variant_summary] : run.summary["variants"].items()) {
    run.crashed += variant_summary["crashed"].get<int>();
    run.diverged += variant_summary["diverged"].get<int>();
    run.left_world += variant_summary["left_world"].get<int>();
    run.infrastructure_errors += variant_summary["infrastructure_errors"].get<int>();
  }
  if (!run.interrupted) WriteFileAtomically((root / "summary.json").string(), run.summary.dump(2) + "\n");
  return run;
}

}  // namespace ridgeline::campaigns
