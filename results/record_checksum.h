#pragma once
/// @file
/// The checksums that seal a campaign directory's records and manifest
/// (docs/campaigns.md): written by campaigns/record_store.h and the campaign
/// runner, verified by every reader (campaigns' RecordStore and resume,
/// results' FlightTable loader behind `gate`, `compare` and `report`).
///
/// A sealed document carries "<key>": "fnv1a64:<16 hex>", the FNV-1a 64 hash
/// of the document's compact JSON dump (keys sorted) without that key. The
/// key is "record_checksum" for a flight record, "manifest_checksum" for a
/// manifest. FNV-1a detects corruption and accidental edits; it is not a
/// signature against a deliberate forger.

#include <nlohmann/json.hpp>
#include <string>

namespace ridgeline::results {

inline constexpr const char* kRecordChecksumKey = "record_checksum";
inline constexpr const char* kManifestChecksumKey = "manifest_checksum";

/// "fnv1a64:<16 lowercase hex digits>" of `text`.
std::string ContentHash(const std::string& text);

/// `document` with `key` set to the ContentHash of the rest of it.
nlohmann::json Seal(nlohmann::json document, const char* key);

/// Why `document` fails its `key` checksum ("" when it verifies): not an
/// object, no checksum, or "checksum mismatch (stored X, computed Y)".
std::string ChecksumProblem(const nlohmann::json& document, const char* key);

}  // namespace ridgeline::results
