#pragma once
/// @file
/// The per-flight records of a campaign directory: naming, sealing with a
/// checksum, and a streaming reader for the results code.
///
/// Layout (docs/campaigns.md; the record and its path are results/flight_record.h's):
///   DIR/manifest.json                    campaign identity (campaign_runner.h MakeManifest)
///   DIR/flights/<variant>/<index>.json   one record per flight, index zero-padded to 6
/// A record is written once, atomically (temporary file, fsync, rename), so
/// a kill at any moment leaves either no record or a complete one. Each
/// record carries "record_checksum": "fnv1a64:<16 hex>", the FNV-1a 64 hash
/// of the record's compact JSON dump without that key; readers verify it.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "results/flight_record.h"
#include "results/record_checksum.h"

namespace ridgeline::campaigns {

/// A record or manifest that is unreadable, malformed or fails its checksum.
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "fnv1a64:<16 lowercase hex digits>" of `text` (not cryptographic; detects corruption).
using results::ContentHash;

/// `record` with "record_checksum" set over the rest of it.
nlohmann::json SealRecord(nlohmann::json record);

/// The exact file text of a sealed record (what is written to disk).
std::string RecordFileText(const nlohmann::json& sealed_record);

/// Parses a record file's text and verifies its checksum.
/// @throws RecordError naming `path` on bad JSON or a checksum mismatch.
nlohmann::json ParseRecord(const std::string& text, const std::string& path);

/// ParseRecord, then results::FlightRecord::FromJson.
/// @throws RecordError naming `path` and the JSON path of a malformed field.
results::FlightRecord ReadRecord(const std::string& text, const std::string& path);

/// ReadRecord of the file of (variant, flight) in the campaign directory
/// `directory` (results::RecordPath).
/// @throws RecordError as ReadRecord, if unreadable, or if the record is
///         another variant's or flight's (a copied or renamed record).
results::FlightRecord ReadRecordFile(const std::filesystem::path& directory, const std::string& variant, int flight);

/// `manifest` with "manifest_checksum" set over the rest of it (results/record_checksum.h).
nlohmann::json SealManifest(nlohmann::json manifest);

/// Parses a manifest file's text and verifies its checksum.
/// @throws RecordError naming `path` on bad JSON, no checksum or a mismatch.
nlohmann::json ParseManifest(const std::string& text, const std::string& path);

/// Reads a whole file. @throws RecordError naming `path` if unreadable.
std::string ReadWholeFile(const std::filesystem::path& path);

/// Read access to the records of a campaign directory, in (variant, flight)
/// order: variants in the manifest's order, flights ascending. Reads one
/// record at a time (memory does not grow with the flight count).
class RecordStore {
 public:
  /// Opens `directory` and reads its manifest.json.
  /// @throws RecordError if the manifest is missing or malformed.
  explicit RecordStore(std::filesystem::path directory);

  const std::filesystem::path& directory() const { return directory_; }
  const nlohmann::json& manifest() const { return manifest_; }
  /// Variants in the manifest's order.
  const std::vector<std::string>& variants() const { return variants_; }
  int flights_per_variant() const { return flights_per_variant_; }
  /// Shard of the directory (manifest "shard"; 0 of 1 when unsharded).
  int shard_index() const { return shard_index_; }
  int shard_count() const { return shard_count_; }
  /// True if `flight` belongs to this directory's shard (flight mod count == index).
  bool InShard(int flight) const { return flight % shard_count_ == shard_index_; }

  /// True if the record file of (variant, flight) exists (not verified).
  bool Has(const std::string& variant, int flight) const;
  /// The verified record of (variant, flight), or nullopt if it does not exist.
  /// @throws RecordError if it exists but is corrupt or malformed.
  std::optional<results::FlightRecord> Read(const std::string& variant, int flight) const;
  /// Calls `visit` with every existing record of this shard, verified, in
  /// (variant, flight) order. @throws RecordError at the first corrupt record.
  void ForEach(const std::function<void(const results::FlightRecord& record)>& visit) const;
  /// (variant, flight) pairs of this shard without a record, in order.
  std::vector<std::pair<std::string, int>> Missing() const;

 private:
  std::filesystem::path directory_;
  nlohmann::json manifest_;
  std::vector<std::string> variants_;
  int flights_per_variant_ = 0;
  int shard_index_ = 0;
  int shard_count_ = 1;
};

}  // namespace ridgeline::campaigns
