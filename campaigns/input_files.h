#pragma once
/// @file
/// The files a campaign spec names (a DEM, a scanned OctoMap, dispersion
/// CSVs): resolved against the spec's folder, opened, decoded and hashed
/// once when the spec is read, so a missing, truncated or unreadable file is
/// refused before the first flight, and the manifest and every record's
/// world_hash cover the files' contents.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/spec_json.h"
#include "world/world_spec.h"

namespace ridgeline::campaigns {

/// One input file as a spec names it.
struct InputFile {
  std::string json_path;     ///< Where the spec names it, e.g. "/scenario/world/terrain/dem_file".
  std::string path;          ///< The resolved path that was read.
  std::string content_hash;  ///< results::ContentHash of the file's bytes.
  std::uintmax_t bytes = 0;  ///< Size [bytes].
};

/// Scenario fields (JSON pointers under "/scenario") whose value names a file.
const std::vector<std::string>& ScenarioFileFields();

/// `name` resolved against `base_directory`: an absolute, lexically normal
/// path; "" stays "" (no file).
std::string ResolveInputPath(const std::string& name, const std::string& base_directory);

/// Resolves every ScenarioFileFields() entry of `scenario_json` in place.
void ResolveScenarioFiles(nlohmann::json* scenario_json, const std::string& base_directory);

/// Reads `path` whole and hashes it. A file that is missing, not a regular
/// file or unreadable is recorded in `diagnostics` at `json_path` and the
/// returned entry has an empty content_hash.
InputFile ReadInputFile(const std::string& path, const std::string& json_path, SpecDiagnostics* diagnostics);

/// Decodes the DEM and the OctoMap of `world` on its own corridor, or on
/// `region` when given (the part a flight builds; world_geometry.h), each
/// alone, so a problem names its field under `json_prefix`, e.g.
/// "/scenario/world": a truncated or corrupt file, a DEM that cannot be
/// reprojected or one that does not cover the corridor is recorded in `diagnostics`.
void CheckWorldFiles(const world::WorldSpec& world, const std::string& json_prefix, SpecDiagnostics* diagnostics,
                     const world::BuildRegion* region = nullptr);

/// The manifest's "inputs": one {"path", "file", "content_hash", "bytes"} per entry.
nlohmann::json InputsToJson(const std::vector<InputFile>& inputs);

/// One message per input of `current` whose content differs from the one
/// recorded in `recorded` (a manifest's "inputs") or that it does not list;
/// empty when all are the same.
std::vector<std::string> ChangedInputs(const nlohmann::json& recorded, const std::vector<InputFile>& current);

/// The entries of a manifest's "inputs" (InputsToJson); malformed entries are skipped.
std::vector<InputFile> InputsFromJson(const nlohmann::json& inputs);

/// @throws SpecError listing ChangedInputs(manifest["inputs"], current), each
/// naming `source`, when any input changed since the run of `manifest`.
void RefuseChangedInputs(const nlohmann::json& manifest, const std::vector<InputFile>& current,
                         const std::string& source);

/// Content hash of a flown world: results::ContentHash of `world_json` with
/// each named file replaced by its content hash from `inputs`, so it changes
/// with a file's contents and not with where the file lies. A world that
/// names no file hashes as its JSON alone.
std::string WorldHash(const nlohmann::json& world_json, const std::vector<InputFile>& inputs);

}  // namespace ridgeline::campaigns
