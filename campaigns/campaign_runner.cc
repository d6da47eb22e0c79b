#include "campaigns/campaign_runner.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "campaigns/atomic_file.h"
#include "campaigns/flight_simulation.h"
#include "campaigns/version.h"

namespace ridgeline::campaigns {
namespace {

std::string RecordName(int index) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%06d.json", index);
  return buffer;
}

nlohmann::json Range(const std::vector<double>& values) {
  if (values.empty()) return {{"count", 0}, {"min", nullptr}, {"max", nullptr}, {"mean", nullptr}};
  double sum = 0.0;
  for (double v : values) sum += v;
  return {{"count", values.size()},
          {"min", *std::min_element(values.begin(), values.end())},
          {"max", *std::max_element(values.begin(), values.end())},
          {"mean", sum / static_cast<double>(values.size())}};
}

}  // namespace

nlohmann::json FlightRecord(const CampaignSpec& spec, const VariantSpec& variant, int index) {
  const FlightSummary summary =
      FlyFlight(variant.scenario, FlightSeed{spec.seed, static_cast<std::uint64_t>(index)});
  nlohmann::json record;
  record["campaign"] = spec.name;
  record["variant"] = variant.name;
  record["flight"] = index;
  record["seed"] = spec.seed;
  record["result"] = SummaryToJson(summary);
  return record;
}

nlohmann::json SummariseVariant(const std::vector<nlohmann::json>& records) {
  std::vector<double> adjustment_all, adjustment_up, adjustment_down, min_clearance;
  int completed = 0, crashed = 0, diverged = 0, unsettled = 0, events = 0;
  for (const nlohmann::json& record : records) {
    const nlohmann::json& result = record["result"];
    const std::string outcome = result["outcome"];
    completed += outcome == "completed";
    crashed += outcome == "crashed";
    diverged += outcome == "diverged";
    min_clearance.push_back(result["min_clearance_m"].get<double>());
    for (const nlohmann::json& event : result["events"]) {
      ++events;
      if (!event["settled"].get<bool>()) {
        ++unsettled;
        continue;
      }
      const double time = event["adjustment_time_s"].get<double>();
      adjustment_all.push_back(time);
      (event["kind"] == "step_up" ? adjustment_up : adjustment_down).push_back(time);
    }
  }
  nlohmann::json summary;
  summary["flights"] = records.size();
  summary["completed"] = completed;
  summary["crashed"] = crashed;
  summary["diverged"] = diverged;
  summary["events"] = events;
  summary["unsettled_events"] = unsettled;
  summary["adjustment_time_s"] = Range(adjustment_all);
  summary["adjustment_time_step_up_s"] = Range(adjustment_up);
  summary["adjustment_time_step_down_s"] = Range(adjustment_down);
  summary["min_clearance_m"] = Range(min_clearance);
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
      variants.push_back(variant);
    }
  }
  if (options.threads < 0) throw std::invalid_argument("--threads must be >= 0");
  if (options.flights < 0 || options.flights > CampaignSpec::kMaxFlights) {
    throw std::invalid_argument("--flights must be in [1, " + std::to_string(CampaignSpec::kMaxFlights) + "]");
  }
  const int flights = options.flights > 0 ? options.flights : spec.flights;

  namespace fs = std::filesystem;
  const fs::path root(options.output_directory);
  std::error_code error;
  if (fs::exists(root, error)) {
    if (!fs::is_directory(root, error)) throw std::runtime_error(root.string() + ": exists and is not a directory");
    if (!fs::is_empty(root, error) && !options.force) {
      throw std::runtime_error(root.string() + ": output directory is not empty (use --force to overwrite)");
    }
  }
  for (const VariantSpec* variant : variants) {
    fs::create_directories(root / "flights" / variant->name, error);
    if (error) throw std::runtime_error((root / "flights" / variant->name).string() + ": cannot create: " + error.message());
  }

  nlohmann::json manifest;
  manifest["ridgeline_version"] = kVersion;
  manifest["git_revision"] = kGitRevision;
  manifest["campaign"] = spec.name;
  manifest["seed"] = spec.seed;
  manifest["flights_per_variant"] = flights;
  nlohmann::json variant_names = nlohmann::json::array();
  for (const VariantSpec* variant : variants) variant_names.push_back(variant->name);
  manifest["variants"] = variant_names;
  manifest["spec"] = spec.ToResolvedJson();
  WriteFileAtomically((root / "manifest.json").string(), manifest.dump(2) + "\n");

  const std::size_t total = variants.size() * static_cast<std::size_t>(flights);
  std::vector<nlohmann::json> records(total);
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, total, [&](std::size_t job) {
      const VariantSpec& variant = *variants[job / static_cast<std::size_t>(flights)];
      const int index = static_cast<int>(job % static_cast<std::size_t>(flights));
      records[job] = FlightRecord(spec, variant, index);
      WriteFileAtomically((root / "flights" / variant.name / RecordName(index)).string(),
                          records[job].dump(2) + "\n");
    });
  });

  CampaignRunSummary run;
  run.flights_per_variant = flights;
  run.variants = static_cast<int>(variants.size());
  run.flights_flown = static_cast<int>(total);
  run.summary["campaign"] = spec.name;
  run.summary["seed"] = spec.seed;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const auto begin = records.begin() + static_cast<std::ptrdiff_t>(v * static_cast<std::size_t>(flights));
    const std::vector<nlohmann::json> variant_records(begin, begin + flights);
    nlohmann::json variant_summary = SummariseVariant(variant_records);
    run.crashed += variant_summary["crashed"].get<int>();
    run.diverged += variant_summary["diverged"].get<int>();
    run.summary["variants"][variants[v]->name] = variant_summary;
  }
  WriteFileAtomically((root / "summary.json").string(), run.summary.dump(2) + "\n");
  return run;
}

}  // namespace ridgeline::campaigns
