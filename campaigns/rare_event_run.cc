#include "campaigns/rare_event_run.h"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "campaigns/atomic_file.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/directory_lock.h"
#include "campaigns/dispersion.h"
#include "campaigns/progress_reporter.h"
#include "campaigns/record_store.h"
#include "results/cma_es_search.h"
#include "results/flight_margins.h"
#include "results/flight_record.h"
#include "results/importance_sampling.h"
#include "results/json_input.h"
#include "results/record_checksum.h"
#include "results/subset_simulation.h"

namespace ridgeline::campaigns {
namespace fs = std::filesystem;
namespace {

constexpr int kLowestKept = 10;
constexpr const char* kResultFile = "estimate.json";
constexpr const char* kResultFormat = "ridgeline-rare-event-1";

/// Phi(z), kept inside (0, 1) where the double rounds to an end.
double NormalCoordinate(double z) {
  const double u = 0.5 * std::erfc(-z / std::sqrt(2.0));
  return std::clamp(u, std::numeric_limits<double>::min(), 1.0 - std::numeric_limits<double>::epsilon() / 2.0);
}

std::unique_ptr<results::RareEventEstimator> MakeEstimator(const RareEventRunOptions& options, int dimension,
                                                           std::uint64_t seed, long batch) {
  if (options.method == RareEventMethod::kCmaEs) {
    results::CmaEsOptions cma;
    cma.dimension = dimension;
    cma.seed = seed;
    cma.population = batch;
    cma.budget = options.budget;
    return std::make_unique<results::CmaEsSearch>(cma);
  }
  if (options.method == RareEventMethod::kSubset) {
    results::SubsetSimulationOptions subset;
    subset.dimension = dimension;
    subset.seed = seed;
    subset.samples_per_level = batch;
    subset.budget = options.budget;
    subset.target_cov = options.target_cov;
    subset.confidence = options.confidence;
    return std::make_unique<results::SubsetSimulation>(subset);
  }
  results::CrossEntropyOptions ce;
  ce.dimension = dimension;
  ce.seed = seed;
  ce.samples_per_stage = batch;
  ce.budget = options.budget;
  ce.confidence = options.confidence;
  ce.target_cov = options.target_cov;
  if (options.method == RareEventMethod::kCrossEntropy) {
    ce.level_floor = -std::numeric_limits<double>::infinity();
    ce.max_adaptive_stages = static_cast<int>(std::min<long>(options.budget / batch, 1'000'000));
    ce.target_cov = 0.0;
  }
  return std::make_unique<results::CrossEntropyImportanceSampling>(ce);
}

nlohmann::json FlightJson(const RareEventFlight& flight) {
  nlohmann::json json = {{"flight", flight.flight},
                         {"margin", results::MarginsToJson({{"m", flight.margin}})["m"]},
                         {"reliability_index", flight.reliability_index}};
  json["log_density"] = flight.log_density ? nlohmann::json(*flight.log_density) : nlohmann::json(nullptr);
  return json;
}

nlohmann::json NumberOrNull(double value) { return std::isfinite(value) ? nlohmann::json(value) : nullptr; }

nlohmann::json RareManifest(const CampaignSpec& spec, long flights, const std::string& variant,
                            const nlohmann::json& plan) {
  nlohmann::json manifest = MakeManifest(spec, static_cast<int>(flights), {variant}, ShardSpec{}, false);
  manifest.erase(results::kManifestChecksumKey);
  manifest["rare_event"] = plan;
  return SealManifest(std::move(manifest));
}

std::string ManifestText(const nlohmann::json& manifest) { return manifest.dump(2) + "\n"; }

/// Opens the output directory for a run with `manifest_text` (`budget`
/// flights): returns whether records already there are kept.
bool OpenDirectory(const fs::path& root, const CampaignSpec& spec, const RareEventRunOptions& options,
                   const nlohmann::json& plan, const std::string& manifest_text) {
  std::error_code error;
  bool has_manifest = fs::exists(root / "manifest.json", error);
  const bool sharded = options.shard.count > 1;
  if (sharded && !has_manifest) {
    if (HoldsNothingButLocksAndAManifestTemporary(root)) return false;
    // Another shard may have put its manifest in place since the first look.
    has_manifest = fs::exists(root / "manifest.json", error);
  }
  if (options.resume || sharded) {
    if (!has_manifest) {
      if (!IsEmptyApartFromLock(root)) {
        throw std::runtime_error(root.string() + (sharded ? ": not empty and no manifest.json: no run a shard can join"
                                                          : ": nothing to resume (no manifest.json)"));
      }
      return false;
    }
    const std::string existing = ReadWholeFile(root / "manifest.json");
    if (existing == manifest_text) return true;
    // A finished run's manifest declares the flights it took.
    const nlohmann::json old = results::ParseJson(existing);
    if (old.is_object() && old.contains("flights_per_variant") && old["flights_per_variant"].is_number_integer()) {
      const long flights = old["flights_per_variant"].get<long>();
      if (flights >= 1 && flights <= options.budget &&
          ManifestText(RareManifest(spec, flights, options.variant, plan)) == existing) {
        return true;
      }
    }
    throw std::runtime_error(root.string() + (sharded ? ": cannot join as a shard" : ": cannot resume") +
                             ": its manifest.json is another run's (same spec, variant, "
                             "requirement, method, budget and build are required; use --force to start over)");
  }
  if (IsEmptyApartFromLock(root)) return false;
  if (!options.force) {
    throw std::runtime_error(root.string() +
                             ": output directory is not empty (use --resume to continue the run in it or --force "
                             "to start over)");
  }
  if (has_manifest) {
    fs::remove_all(root / "flights", error);
    for (const char* file : {"manifest.json", kResultFile, "summary.json", "gates.md", "gates.junit.xml"}) {
      fs::remove(root / file, error);
    }
    fs::remove_all(root / "report", error);
  }
  return false;
}

/// Where a batch flight's record came from.
enum class FlightSource : unsigned char { kNone, kFlown, kKept, kShard };

constexpr std::chrono::milliseconds kShardPollInterval{200};

struct PresentRecord {
  std::optional<results::FlightRecord> record;
  bool corrupt = false;  ///< A record file was there and failed its check; it is removed.
};

/// The record of flight `index` if its file is there and sound.
PresentRecord ReadPresentRecord(const fs::path& root, const std::string& variant, long index) {
  PresentRecord present;
  const fs::path path = results::RecordPath(root, variant, static_cast<int>(index));
  std::error_code error;
  if (!fs::exists(path, error)) return present;
  try {
    present.record = ReadRecordFile(root, variant, static_cast<int>(index));
  } catch (const RecordError&) {
    fs::remove(path, error);
    present.corrupt = true;
  }
  return present;
}

/// The flight of `sample` as `record` flew it; a margin that could not be computed is -inf.
RareEventFlight BatchFlight(const results::RareEventSample& sample, const results::FlightRecord& record,
                            const std::string& requirement) {
  RareEventFlight flight;
  flight.flight = sample.index;
  flight.log_density = record.log_density;
  double squared = 0.0;
  for (const double value : sample.z) squared += value * value;
  flight.reliability_index = std::sqrt(squared);
  const double margin = record.margins && record.margins->contains(requirement)
                            ? record.margins->at(requirement)
                            : std::numeric_limits<double>::quiet_NaN();
  flight.margin = std::isnan(margin) ? -std::numeric_limits<double>::infinity() : margin;
  return flight;
}

/// Keeps the `kLowestKept` lowest margins, ascending (ties by flight).
void KeepLowest(std::vector<RareEventFlight>* lowest, const RareEventFlight& flight) {
  const auto before = [](const RareEventFlight& a, const RareEventFlight& b) {
    return a.margin < b.margin || (a.margin == b.margin && a.flight < b.flight);
  };
  lowest->insert(std::upper_bound(lowest->begin(), lowest->end(), flight, before), flight);
  if (lowest->size() > static_cast<std::size_t>(kLowestKept)) lowest->pop_back();
}

}  // namespace

const char* RareEventMethodName(RareEventMethod method) {
  switch (method) {
    case RareEventMethod::kImportance:
      return "importance";
    case RareEventMethod::kSubset:
      return "subset";
    case RareEventMethod::kCrossEntropy:
      return "cross-entropy";
    case RareEventMethod::kCmaEs:
      return "cma-es";
  }
  return "?";
}

bool IsSearchMethod(RareEventMethod method) {
  return method == RareEventMethod::kCrossEntropy || method == RareEventMethod::kCmaEs;
}

long RareEventDefaultBatch(RareEventMethod method, int factors) {
  if (method == RareEventMethod::kCmaEs) return results::CmaEsDefaultPopulation(factors);
  return IsSearchMethod(method) ? 50 : 1000;
}

std::vector<std::string> RequirementNames(const CampaignSpec& spec, const std::string& variant) {
  std::vector<std::string> names = {results::kCrashRequirement, results::kDivergedRequirement,
                                    results::kFloorBreachRequirement};
  for (const results::GateSpec& gate : SpecGates(spec)) {
    if (!gate.variant.empty() && gate.variant != variant) continue;
    if (std::find(names.begin(), names.end(), gate.name) == names.end()) names.push_back(gate.name);
  }
  return names;
}

nlohmann::json RareEventPlanJson(const RareEventRunOptions& options) {
  return {{"kind", IsSearchMethod(options.method) ? "search" : "estimate"},
          {"method", RareEventMethodName(options.method)},
          {"variant", options.variant},
          {"requirement", options.requirement},
          {"budget", options.budget},
          {"batch", options.batch},
          {"target_cov", IsSearchMethod(options.method) ? 0.0 : options.target_cov},
          {"confidence", options.confidence}};
}

nlohmann::json RareEventEstimateToJson(const results::RareEventEstimate& estimate) {
  return {{"outcome", results::RareEventOutcomeName(estimate.outcome)},
          {"probability", estimate.probability},
          {"cov", NumberOrNull(estimate.cov)},
          {"confidence", estimate.confidence},
          {"lower", estimate.lower},
          {"upper", estimate.upper},
          {"evaluations", estimate.evaluations},
          {"failures", estimate.failures},
          {"stages", estimate.stages},
          {"effective_sample_size", estimate.effective_sample_size},
          {"max_weight", estimate.max_weight},
          {"plain_mc_evaluations", estimate.plain_mc_evaluations},
          {"variance_reduction", estimate.variance_reduction},
          {"unfinished_level", NumberOrNull(estimate.unfinished_level)}};
}

results::RareEventEstimate RareEventEstimateFromJson(const nlohmann::json& node) {
  results::RareEventEstimate estimate;
  try {
    const std::string outcome = node.at("outcome").get<std::string>();
    bool known = false;
    for (const results::RareEventOutcome candidate :
         {results::RareEventOutcome::kConverged, results::RareEventOutcome::kBudgetExhausted,
          results::RareEventOutcome::kNoFailureSeen}) {
      if (outcome == results::RareEventOutcomeName(candidate)) {
        estimate.outcome = candidate;
        known = true;
      }
    }
    if (!known) throw std::runtime_error("/estimate/outcome: unknown outcome \"" + outcome + "\"");
    const auto number_or = [&](const char* key, double absent) {
      const nlohmann::json& value = node.at(key);
      return value.is_null() ? absent : value.get<double>();
    };
    estimate.probability = node.at("probability").get<double>();
    estimate.cov = number_or("cov", std::numeric_limits<double>::infinity());
    estimate.confidence = node.at("confidence").get<double>();
    estimate.lower = node.at("lower").get<double>();
    estimate.upper = node.at("upper").get<double>();
    estimate.evaluations = node.at("evaluations").get<long>();
    estimate.failures = node.at("failures").get<long>();
    estimate.stages = node.at("stages").get<long>();
    estimate.effective_sample_size = node.at("effective_sample_size").get<double>();
    estimate.max_weight = node.at("max_weight").get<double>();
    estimate.plain_mc_evaluations = node.at("plain_mc_evaluations").get<double>();
    estimate.variance_reduction = node.at("variance_reduction").get<double>();
    estimate.unfinished_level = number_or("unfinished_level", std::numeric_limits<double>::quiet_NaN());
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(std::string("/estimate: ") + error.what());
  }
  return estimate;
}

nlohmann::json ReadRareEventResult(const std::string& directory) {
  const std::string path = (fs::path(directory) / kResultFile).string();
  nlohmann::json result;
  try {
    result = results::ParseJson(ReadWholeFile(path));
  } catch (const std::exception& error) {
    throw std::runtime_error(path + ": " + error.what());
  }
  if (!result.is_object() || result.value("format", "") != kResultFormat || !result.contains("estimate")) {
    throw std::runtime_error(path + ": expected a " + std::string(kResultFormat) + " object with \"estimate\"");
  }
  try {
    RareEventEstimateFromJson(result["estimate"]);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(path + ": " + error.what());
  }
  return result;
}

RareEventRunSummary RunRareEvent(const CampaignSpec& spec, const RareEventRunOptions& options) {
  const VariantSpec* variant = spec.FindVariant(options.variant);
  if (variant == nullptr) throw std::invalid_argument("unknown variant \"" + options.variant + "\" in " + spec.source);
  const std::vector<std::string> requirements = RequirementNames(spec, options.variant);
  if (std::find(requirements.begin(), requirements.end(), options.requirement) == requirements.end()) {
    std::string known;
    for (const std::string& name : requirements) known += (known.empty() ? "\"" : ", \"") + name + "\"";
    throw std::invalid_argument("unknown requirement \"" + options.requirement + "\" for variant " + options.variant +
                                " of " + spec.source + " (expected one of " + known + ")");
  }
  const std::vector<std::string> factors = DesignFactors(spec.dispersions);
  if (factors.empty()) {
    throw std::invalid_argument(spec.source + ": /dispersions: no dispersion to search or estimate over");
  }
  if (static_cast<int>(factors.size()) > results::kMaxRareEventDimension) {
    throw std::invalid_argument(spec.source + ": /dispersions: " + std::to_string(factors.size()) +
                                " dispersions; at most " + std::to_string(results::kMaxRareEventDimension));
  }
  if (options.threads < 0) throw std::invalid_argument("--threads must be >= 0");
  if (options.resume && options.force) throw std::invalid_argument("--resume and --force exclude each other");
  const bool sharded = options.shard.count > 1;
  if (options.shard.count < 1 || options.shard.index < 0 || options.shard.index >= options.shard.count) {
    throw std::invalid_argument("--shard " + std::to_string(options.shard.index) + "/" +
                                std::to_string(options.shard.count) + ": expected 0 <= I < N");
  }
  if (sharded && options.force) {
    throw std::invalid_argument("--force excludes --shard: the shards share the directory (start in an empty one)");
  }
  if (sharded && !(options.shard_wait_s > 0.0)) throw std::invalid_argument("--shard-wait must be > 0 s");
  if (options.budget < 1 || options.budget > CampaignSpec::kMaxFlights) {
    throw std::invalid_argument("--budget must be in [1, " + std::to_string(CampaignSpec::kMaxFlights) + "]");
  }
  const long batch =
      options.batch > 0
          ? options.batch
          : std::min(RareEventDefaultBatch(options.method, static_cast<int>(factors.size())), options.budget);
  // The estimator validates its options (budget >= batch, target CoV, ...) before any file is written.
  std::unique_ptr<results::RareEventEstimator> estimator =
      MakeEstimator(options, static_cast<int>(factors.size()), spec.seed, batch);
  RareEventRunOptions resolved = options;
  resolved.batch = batch;
  const nlohmann::json plan = RareEventPlanJson(resolved);

  const fs::path root(options.output_directory);
  std::error_code error;
  CreateOutputDirectory(root);
  const DirectoryLock lock(root, sharded ? std::string(kLockFileName) + ".shard-" + std::to_string(options.shard.index)
                                         : std::string(kLockFileName));
  const std::string manifest_text = ManifestText(RareManifest(spec, options.budget, options.variant, plan));
  // A shard reads the records already there: its own from before and the other shards'.
  const bool kept = OpenDirectory(root, spec, options, plan, manifest_text);
  if (!kept) WriteFileAtomically((root / "manifest.json").string(), manifest_text);
  const bool resume = kept || sharded;
  fs::create_directories(root / "flights" / options.variant, error);
  if (error) throw std::runtime_error((root / "flights" / options.variant).string() + ": cannot create");

  RareEventRunSummary run;
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  ProgressReporter progress(options.budget, 0, options.progress);
  const auto stopped = [&] { return options.stop != nullptr && options.stop->load(); };
  while (!estimator->Finished()) {
    if (stopped()) {
      run.interrupted = true;
      break;
    }
    const std::vector<results::RareEventSample> samples(estimator->Ask().begin(), estimator->Ask().end());
    std::vector<RareEventFlight> flights(samples.size());
    std::vector<FlightSource> sources(samples.size(), FlightSource::kNone);
    const auto settle = [&](std::size_t i, const results::FlightRecord& record, FlightSource source) {
      flights[i] = BatchFlight(samples[i], record, options.requirement);
      sources[i] = source;
      progress.FlightDone(flights[i].margin <= 0.0);
    };
    const auto fly = [&](std::size_t i) {
      const results::RareEventSample& sample = samples[i];
      std::vector<double> u(sample.z.size());
      std::transform(sample.z.begin(), sample.z.end(), u.begin(), NormalCoordinate);
      const int index = static_cast<int>(sample.index);
      const results::FlightRecord record = FlyRecordAtCoordinates(spec, *variant, index, u);
      WriteFileAtomically(results::RecordPath(root, options.variant, index).string(),
                          RecordFileText(SealRecord(record.ToJson())));
      settle(i, record, FlightSource::kFlown);
    };
    // Flies (or, with read_first, first reads) the flights at `positions` in parallel.
    const auto fly_all = [&](const std::vector<std::size_t>& positions, bool read_first) {
      arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, positions.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& range) {
              for (std::size_t j = range.begin(); j != range.end(); ++j) {
                if (stopped()) return;
                const std::size_t i = positions[j];
                if (read_first) {
                  const PresentRecord present = ReadPresentRecord(root, options.variant, samples[i].index);
                  if (present.record) {
                    settle(i, *present.record, FlightSource::kKept);
                    continue;
                  }
                }
                fly(i);
              }
            },
            tbb::simple_partitioner());
      });
    };
    std::vector<std::size_t> mine;
    std::vector<std::size_t> theirs;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      (options.shard.Contains(static_cast<int>(samples[i].index)) ? mine : theirs).push_back(i);
    }
    fly_all(mine, resume);
    // The other shards' flights of this batch: read as their records appear.
    auto last_record = std::chrono::steady_clock::now();
    while (!theirs.empty() && !stopped()) {
      std::vector<std::size_t> missing;
      for (const std::size_t i : theirs) {
        const PresentRecord present = ReadPresentRecord(root, options.variant, samples[i].index);
        if (present.record) {
          settle(i, *present.record, FlightSource::kShard);
        } else if (present.corrupt) {
          fly(i);
        } else {
          missing.push_back(i);
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (missing.size() < theirs.size()) last_record = now;
      theirs.swap(missing);
      if (theirs.empty()) break;
      if (std::chrono::duration<double>(now - last_record).count() > options.shard_wait_s) {
        std::cerr << "ridgeline: shard " << options.shard.index << "/" << options.shard.count << ": no record of the "
                  << "other shards for " << options.shard_wait_s << " s: flying the batch's " << theirs.size()
                  << " missing flights here\n";
        fly_all(theirs, false);
        break;
      }
      std::this_thread::sleep_for(kShardPollInterval);
    }
    const auto from = [&](FlightSource source) { return std::count(sources.begin(), sources.end(), source); };
    if (from(FlightSource::kNone) > 0) {
      run.interrupted = true;
      run.flights_flown += from(FlightSource::kFlown);
      break;
    }
    for (std::size_t i = 0; i < flights.size(); ++i) {
      const RareEventFlight& flight = flights[i];
      estimator->Tell(flight.flight, flight.margin);
      ++run.flights;
      switch (sources[i]) {
        case FlightSource::kKept:
          ++run.flights_resumed;
          break;
        case FlightSource::kShard:
          ++run.flights_from_shards;
          break;
        default:
          ++run.flights_flown;
      }
      if (flight.margin == -std::numeric_limits<double>::infinity()) ++run.not_evidence;
      KeepLowest(&run.lowest, flight);
      if (flight.margin > 0.0) continue;
      if (!run.first_failure || flight.flight < *run.first_failure) run.first_failure = flight.flight;
      constexpr double kNoDensity = -std::numeric_limits<double>::infinity();
      if (!run.most_likely_failure ||
          flight.log_density.value_or(kNoDensity) > run.most_likely_failure->log_density.value_or(kNoDensity)) {
        run.most_likely_failure = flight;
      }
    }
  }
  progress.Finish();
  run.estimate = estimator->Result();
  if (run.interrupted) return run;

  // The finished run declares the flights it took, so report and gate see no missing record.
  WriteFileAtomically((root / "manifest.json").string(),
                      ManifestText(RareManifest(spec, run.flights, options.variant, plan)));
  nlohmann::json& result = run.result;
  result["format"] = kResultFormat;
  result["campaign"] = spec.name;
  result["seed"] = spec.seed;
  result["plan"] = plan;
  result["factors"] = factors;
  result["estimate"] = RareEventEstimateToJson(run.estimate);
  result["flights"] = run.flights;
  result["not_evidence"] = run.not_evidence;
  result["first_failure"] = run.first_failure ? nlohmann::json(*run.first_failure) : nlohmann::json(nullptr);
  result["lowest_margins"] = nlohmann::json::array();
  for (const RareEventFlight& flight : run.lowest) result["lowest_margins"].push_back(FlightJson(flight));
  result["most_likely_failure"] =
      run.most_likely_failure ? FlightJson(*run.most_likely_failure) : nlohmann::json(nullptr);
  WriteFileAtomically((root / kResultFile).string(), result.dump(2) + "\n");
  return run;
}

}  // namespace ridgeline::campaigns
