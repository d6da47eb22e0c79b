#include "campaigns/record_store.h"

#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "results/flight_table.h"
#include "results/json_input.h"
#include "results/safe_name.h"

namespace ridgeline::campaigns {

nlohmann::json SealRecord(nlohmann::json record) {
  return results::Seal(std::move(record), results::kRecordChecksumKey);
}

nlohmann::json SealManifest(nlohmann::json manifest) {
  return results::Seal(std::move(manifest), results::kManifestChecksumKey);
}

nlohmann::json ParseManifest(const std::string& text, const std::string& path) {
  nlohmann::json manifest;
  try {
    manifest = results::ParseJson(text);
  } catch (const results::JsonInputError& error) {
    throw RecordError(path + ": not valid JSON: " + error.what());
  }
  const std::string problem = results::ChecksumProblem(manifest, results::kManifestChecksumKey);
  if (!problem.empty()) throw RecordError(path + ": manifest refused: " + problem);
  return manifest;
}

std::string RecordFileText(const nlohmann::json& sealed_record) { return sealed_record.dump(2) + "\n"; }

nlohmann::json ParseRecord(const std::string& text, const std::string& path) {
  nlohmann::json record;
  try {
    record = results::ParseJson(text);
  } catch (const results::JsonInputError& error) {
    throw RecordError(path + ": not valid JSON: " + error.what());
  }
  const std::string problem = results::ChecksumProblem(record, results::kRecordChecksumKey);
  if (!problem.empty()) throw RecordError(path + ": flight record refused: " + problem);
  return record;
}

results::FlightRecord ReadRecord(const std::string& text, const std::string& path) {
  const nlohmann::json record = ParseRecord(text, path);
  try {
    return results::FlightRecord::FromJson(record, path);
  } catch (const results::InputError& error) {
    throw RecordError(error.what());
  }
}

results::FlightRecord ReadRecordFile(const std::filesystem::path& directory, const std::string& variant, int flight) {
  const std::filesystem::path path = results::RecordPath(directory, variant, flight);
  results::FlightRecord record = ReadRecord(ReadWholeFile(path), path.string());
  if (record.variant != variant) {
    throw RecordError(path.string() + ": /variant: " + results::EchoJson(record.variant) + " in the folder of " +
                      results::EchoJson(variant));
  }
  if (record.flight != flight) {
    throw RecordError(path.string() + ": /flight: " + std::to_string(record.flight) + " in a file not named " +
                      results::RecordFileName(flight) + " (a copied or renamed record)");
  }
  return record;
}

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw RecordError(path.string() + ": cannot open for reading");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

namespace {

/// `value` as an int; nlohmann's get<int>() of an out-of-range floating-point
/// number is undefined behaviour (found by tests/fuzz/manifest_fuzzer.cc).
int ManifestInt(const nlohmann::json& value, const std::string& path, const char* key) {
  const bool fits = value.is_number_unsigned()  ? std::in_range<int>(value.get<std::uint64_t>())
                    : value.is_number_integer() ? std::in_range<int>(value.get<std::int64_t>())
                                                : false;
  if (!fits) throw RecordError(path + ": " + key + ": expected an integer, found " + results::EchoJson(value));
  return value.get<int>();
}

}  // namespace

RecordStore::RecordStore(std::filesystem::path directory) : directory_(std::move(directory)) {
  const std::filesystem::path path = directory_ / "manifest.json";
  try {
    manifest_ = ParseManifest(ReadWholeFile(path), path.string());
    for (const nlohmann::json& name : manifest_.at("variants")) {
      variants_.push_back(name.get<std::string>());
      const std::string problem = results::UnsafeNameProblem(variants_.back());
      if (!problem.empty())
        throw RecordError(path.string() + ": /variants: variant name " + results::EchoJson(name) + " " + problem);
    }
    flights_per_variant_ = ManifestInt(manifest_.at("flights_per_variant"), path.string(), "/flights_per_variant");
    if (manifest_.contains("shard")) {
      shard_index_ = ManifestInt(manifest_["shard"].at("index"), path.string(), "/shard/index");
      shard_count_ = ManifestInt(manifest_["shard"].at("count"), path.string(), "/shard/count");
      if (shard_count_ < 1 || shard_index_ < 0 || shard_index_ >= shard_count_) {
        throw RecordError(path.string() + ": invalid shard " + results::EchoJson(manifest_["shard"]));
      }
    }
  } catch (const nlohmann::json::exception& error) {
    throw RecordError(path.string() + ": not a campaign manifest: " + error.what());
  }
}

bool RecordStore::Has(const std::string& variant, int flight) const {
  std::error_code error;
  return std::filesystem::exists(results::RecordPath(directory_, variant, flight), error);
}

std::optional<results::FlightRecord> RecordStore::Read(const std::string& variant, int flight) const {
  std::error_code error;
  if (!std::filesystem::exists(results::RecordPath(directory_, variant, flight), error)) return std::nullopt;
  return ReadRecordFile(directory_, variant, flight);
}

void RecordStore::ForEach(const std::function<void(const results::FlightRecord& record)>& visit) const {
  for (const std::string& variant : variants_) {
    for (int flight = shard_index_; flight < flights_per_variant_; flight += shard_count_) {
      if (const auto record = Read(variant, flight)) visit(*record);
    }
  }
}

std::vector<std::pair<std::string, int>> RecordStore::Missing() const {
  std::vector<std::pair<std::string, int>> missing;
  for (const std::string& variant : variants_) {
    for (int flight = shard_index_; flight < flights_per_variant_; flight += shard_count_) {
      if (!Has(variant, flight)) missing.emplace_back(variant, flight);
    }
  }
  return missing;
}

}  // namespace ridgeline::campaigns
