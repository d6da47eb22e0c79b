#include "results/flight_table_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>

#include "results/flight_outcome.h"
#include "results/flight_record.h"
#include "results/json_input.h"
#include "results/record_checksum.h"
#include "results/safe_name.h"

namespace ridgeline::results {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot be read");
  try {
    return ParseJson(in);
  } catch (const JsonInputError& error) {
    throw InputError(path.string() + ": not valid JSON (" + error.what() + ")");
  }
}

/// ReadJson plus the checksum of results/record_checksum.h under `key`.
nlohmann::json ReadSealedJson(const std::filesystem::path& path, const char* key, const char* what) {
  nlohmann::json document = ReadJson(path);
  const std::string problem = ChecksumProblem(document, key);
  if (!problem.empty()) throw InputError(path.string() + ": " + what + " refused: " + problem);
  return document;
}

nlohmann::json ReadManifest(const std::filesystem::path& directory) {
  const std::filesystem::path manifest_path = directory / "manifest.json";
  if (!std::filesystem::exists(manifest_path)) {
    throw InputError(manifest_path.string() + ": missing (is " + directory.string() +
                     " a campaign directory written by `ridgeline run`?)");
  }
  return ReadSealedJson(manifest_path, kManifestChecksumKey, "manifest");
}

double NumberOrNaN(const nlohmann::json& value) { return value.is_number() ? value.get<double>() : kNaN; }

}  // namespace

FlightRow FlightRowFromRecord(const nlohmann::json& record, const std::string& source,
                              const FlightTableOptions& options) {
  FlightRecord typed;
  try {
    typed = FlightRecord::FromJson(record, source);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(source + ": malformed flight record (" + error.what() + ")");
  }
  return FlightRowFromRecord(typed, source, options);
}

FlightRow FlightRowFromRecord(const FlightRecord& record, const std::string& source,
                              const FlightTableOptions& options) {
  FlightRow row;
  try {
    row.variant = record.variant;
    row.flight = record.flight;
    row.seed = record.seed;
    row.outcome = record.outcome;
    if (record.world_hash) row.world_hash = *record.world_hash;
    if (record.margins) row.margins = *record.margins;
    if (record.log_density) row.log_density = *record.log_density;
    for (const auto& [path, value] : record.parameters) {
      if (value.is_number()) row.parameters[path] = value.get<double>();
    }
    const nlohmann::json result = record.ResultJson();
    for (const auto& [key, value] : result.items()) {
      if (value.is_number() || (value.is_null() && key != "crash")) row.metrics[key] = NumberOrNaN(value);
    }
    if (result.contains("estimator") && result["estimator"].is_object()) {
      for (const auto& [key, value] : result["estimator"].items()) {
        if (value.is_number()) row.metrics["estimator." + key] = value.get<double>();
      }
    }
    long unsettled = 0;
    long events = 0;
    double adjustment_max = kNaN;
    double overshoot_max = 0.0;
    double rise_max = kNaN;
    double first_up = kNaN;
    double first_down = kNaN;
    bool seen_up = false;
    bool seen_down = false;
    for (const nlohmann::json& event : record.Events()) {
      if (!event.is_object())
        throw InputError(source + ": /result/events/" + std::to_string(events) + ": expected an object");
      ++events;
      const bool settled = event.value("settled", false);
      const double adjustment = event.contains("adjustment_time_s") ? NumberOrNaN(event["adjustment_time_s"]) : kNaN;
      if (!settled) ++unsettled;
      if (std::isfinite(adjustment)) {
        adjustment_max = std::isfinite(adjustment_max) ? std::max(adjustment_max, adjustment) : adjustment;
      }
      overshoot_max = std::max(overshoot_max, event.contains("overshoot_m") ? NumberOrNaN(event["overshoot_m"]) : 0.0);
      if (event.contains("rise_time_s") && event["rise_time_s"].is_number()) {
        const double rise = event["rise_time_s"].get<double>();
        rise_max = std::isfinite(rise_max) ? std::max(rise_max, rise) : rise;
      }
      const std::string kind = event.value("kind", "");
      if (kind == "step_up" && !seen_up) {
        seen_up = true;
        first_up = adjustment;
      } else if (kind == "step_down" && !seen_down) {
        seen_down = true;
        first_down = adjustment;
      }
    }
    row.metrics["events"] = static_cast<double>(events);
    row.metrics["unsettled_events"] = static_cast<double>(unsettled);
    // An unsettled event never settled: its adjustment time is +inf, not missing.
    constexpr double kNever = std::numeric_limits<double>::infinity();
    row.metrics["adjustment_time_max_s"] = unsettled > 0 ? kNever : adjustment_max;
    if (seen_up && std::isnan(first_up)) first_up = kNever;
    if (seen_down && std::isnan(first_down)) first_down = kNever;
    row.metrics["adjustment_time_step_up_s"] = first_up;
    row.metrics["adjustment_time_step_down_s"] = first_down;
    row.metrics["overshoot_max_m"] = overshoot_max;
    if (std::isfinite(rise_max)) row.metrics["rise_time_max_s"] = rise_max;
    row.failures["crash"] = record.outcome == FlightOutcome::kCrashed;
    row.failures["diverged"] = record.outcome == FlightOutcome::kDiverged;
    const auto min_clearance = row.metrics.find("min_clearance_m");
    const auto below_floor = row.metrics.find("time_below_floor_s");
    if (!options.floor_given && below_floor != row.metrics.end() && !std::isnan(below_floor->second)) {
      row.failures["floor_breach"] = below_floor->second > 0.0;
    } else {
      row.failures["floor_breach"] = min_clearance != row.metrics.end() && !std::isnan(min_clearance->second) &&
                                     min_clearance->second < options.floor_clearance_m;
    }
    row.failures["unsettled"] = unsettled > 0;
    // A diverged flight (its state left the physical envelope) or a flight
    // that never flew (infrastructure error) has no metrics worth a
    // statistic: it counts in the outcome rates above, not in the
    // clearance, tracking or adjustment-time distributions.
    if (record.outcome == FlightOutcome::kDiverged || !IsEvidence(record.outcome)) {
      for (auto& [name, value] : row.metrics) value = kNaN;
    }
    // Nor is a flight that is no evidence anyone's failure.
    if (!IsEvidence(record.outcome)) {
      for (auto& [name, failed] : row.failures) failed = false;
    }
    row.divergence = record.Divergence();
  } catch (const nlohmann::json::exception& error) {
    throw InputError(source + ": malformed flight record (" + error.what() + ")");
  }
  return row;
}

FlightTable LoadFlightTable(const std::string& directory, const FlightTableOptions& options) {
  namespace fs = std::filesystem;
  const fs::path root(directory);
  const fs::path manifest_path = root / "manifest.json";
  const nlohmann::json manifest = ReadManifest(root);
  FlightTable table;
  try {
    table.campaign = RequiredField(manifest, "campaign", manifest_path.string(), "").get<std::string>();
    table.seed = RequiredInteger<std::uint64_t>(RequiredField(manifest, "seed", manifest_path.string(), ""),
                                                manifest_path.string(), "/seed");
    nlohmann::json spec = RequiredField(manifest, "spec", manifest_path.string(), "");
    if (spec.is_object()) spec.erase("gates");  // gates may differ between runs of one spec
    table.spec_json = spec.dump();
    nlohmann::json inputs = nlohmann::json::object();
    if (manifest.contains("inputs") && manifest["inputs"].is_array()) {
      for (const nlohmann::json& input : manifest["inputs"]) {
        inputs[RequiredField(input, "path", manifest_path.string(), "/inputs").get<std::string>()] =
            RequiredField(input, "content_hash", manifest_path.string(), "/inputs");
      }
    }
    table.inputs_json = inputs.dump();
    table.variants = RequiredField(manifest, "variants", manifest_path.string(), "").get<std::vector<std::string>>();
    if (manifest.contains("flights_per_variant")) {
      const long flights =
          RequiredInteger<long>(manifest["flights_per_variant"], manifest_path.string(), "/flights_per_variant");
      long shard_index = 0;
      long shard_count = 1;
      if (manifest.contains("shard")) {
        shard_index = RequiredInteger<long>(RequiredField(manifest["shard"], "index", manifest_path.string(), "/shard"),
                                            manifest_path.string(), "/shard/index");
        shard_count = RequiredInteger<long>(RequiredField(manifest["shard"], "count", manifest_path.string(), "/shard"),
                                            manifest_path.string(), "/shard/count");
        if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
          throw InputError(manifest_path.string() + ": /shard: expected 0 <= index < count");
        }
      }
      // Flights k in [0, flights) with k mod count == index.
      const long declared = flights > shard_index ? (flights - shard_index + shard_count - 1) / shard_count : 0;
      for (const std::string& variant : table.variants) table.declared_flights[variant] = declared;
    }
  } catch (const nlohmann::json::exception& error) {
    throw InputError(manifest_path.string() + ": malformed manifest (" + error.what() + ")");
  }
  for (const std::string& variant : table.variants) {
    const std::string problem = UnsafeNameProblem(variant);
    if (!problem.empty()) {
      throw InputError(manifest_path.string() + ": /variants: variant name " + EchoJson(nlohmann::json(variant)) + " " +
                       problem);
    }
    const fs::path folder = root / "flights" / variant;
    std::vector<fs::path> files;
    if (fs::is_directory(folder)) {
      for (const auto& entry : fs::directory_iterator(folder)) {
        if (entry.path().extension() == ".json") files.push_back(entry.path());
      }
    }
    if (files.empty()) throw InputError(folder.string() + ": no flight records for variant \"" + variant + "\"");
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      FlightRow row =
          FlightRowFromRecord(ReadSealedJson(file, kRecordChecksumKey, "flight record"), file.string(), options);
      if (row.variant != variant) {
        throw InputError(file.string() + ": /variant: \"" + row.variant + "\" in the folder of \"" + variant + "\"");
      }
      if (ParseRecordFileName(file.filename().string()) != row.flight) {
        throw InputError(file.string() + ": /flight: " + std::to_string(row.flight) + " in a file not named " +
                         RecordFileName(static_cast<int>(row.flight)) + " (a copied or renamed record)");
      }
      table.rows.push_back(std::move(row));
    }
  }
  return table;
}

nlohmann::json LoadCampaignGates(const std::string& directory) {
  const nlohmann::json manifest = ReadManifest(directory);
  if (manifest.contains("spec") && manifest["spec"].is_object() && manifest["spec"].contains("gates")) {
    return manifest["spec"]["gates"];
  }
  return nullptr;
}

nlohmann::json ReadJsonFile(const std::string& path) { return ReadJson(path); }

nlohmann::json LoadCampaignManifest(const std::string& directory) { return ReadManifest(directory); }

}  // namespace ridgeline::results
