#include "campaigns/input_files.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

#include "campaigns/spec_json.h"
#include "results/record_checksum.h"
#include "world/world_geometry.h"

namespace ridgeline::campaigns {
namespace fs = std::filesystem;

const std::vector<std::string>& ScenarioFileFields() {
  static const std::vector<std::string> kFields = {"/world/terrain/dem_file", "/world/terrain/octomap_file"};
  return kFields;
}

std::string ResolveInputPath(const std::string& name, const std::string& base_directory) {
  if (name.empty()) return name;
  fs::path path(name);
  if (path.is_relative()) path = fs::path(base_directory.empty() ? "." : base_directory) / path;
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  return (error ? path : absolute).lexically_normal().string();
}

void ResolveScenarioFiles(nlohmann::json* scenario_json, const std::string& base_directory) {
  for (const std::string& field : ScenarioFileFields()) {
    const nlohmann::json::json_pointer pointer(field);
    if (!scenario_json->contains(pointer) || !(*scenario_json)[pointer].is_string()) continue;
    (*scenario_json)[pointer] = ResolveInputPath((*scenario_json)[pointer].get<std::string>(), base_directory);
  }
}

InputFile ReadInputFile(const std::string& path, const std::string& json_path, SpecDiagnostics* diagnostics) {
  InputFile input;
  input.json_path = json_path;
  input.path = path;
  std::error_code error;
  if (!fs::exists(path, error)) {
    diagnostics->Add(json_path, path + ": no such file");
    return input;
  }
  if (!fs::is_regular_file(path, error)) {
    diagnostics->Add(json_path, path + ": not a regular file");
    return input;
  }
  std::ifstream file(path, std::ios::binary);
  std::string bytes;
  if (file) bytes.assign(std::istreambuf_iterator<char>(file), {});
  if (!file && !file.eof()) {
    diagnostics->Add(json_path, path + ": cannot be read (permission or I/O error)");
    return input;
  }
  input.bytes = bytes.size();
  input.content_hash = results::ContentHash(bytes);
  return input;
}

void CheckWorldFiles(const world::WorldSpec& world, const std::string& json_prefix, SpecDiagnostics* diagnostics,
                     const world::BuildRegion* region) {
  const std::pair<const std::string world::TerrainSpec::*, const char*> kFiles[] = {
      {&world::TerrainSpec::dem_file, "/terrain/dem_file"},
      {&world::TerrainSpec::octomap_file, "/terrain/octomap_file"}};
  for (const auto& [member, field] : kFiles) {
    if ((world.terrain.*member).empty()) continue;
    // The file's layer alone on the world's corridor: its problems are its own.
    world::WorldSpec alone;
    alone.x_range_m = world.x_range_m;
    alone.y_range_m = world.y_range_m;
    alone.ceiling_m = world.ceiling_m;
    alone.octomap_resolution_m = world.octomap_resolution_m;
    alone.terrain.resolution_m = world.terrain.resolution_m;
    if (member == &world::TerrainSpec::dem_file) {
      alone.terrain.dem_file = world.terrain.dem_file;
      alone.terrain.dem_vertical_scale = world.terrain.dem_vertical_scale;
      alone.terrain.dem_vertical_offset_m = world.terrain.dem_vertical_offset_m;
      alone.terrain.dem_subtract_minimum = world.terrain.dem_subtract_minimum;
      alone.terrain.dem_origin_xy = world.terrain.dem_origin_xy;
      alone.terrain.dem_origin_lat_lon_deg = world.terrain.dem_origin_lat_lon_deg;
      alone.terrain.dem_rotation_deg = world.terrain.dem_rotation_deg;
    } else {
      alone.terrain.octomap_file = world.terrain.octomap_file;
      alone.terrain.octomap_fill_radius_m = world.terrain.octomap_fill_radius_m;
      alone.terrain.octomap_max_hole_fraction = world.terrain.octomap_max_hole_fraction;
    }
    try {
      world::BuildWorldGeometry(alone, world::WorldKey(alone, 0, 0), region);
    } catch (const std::exception& error) {
      diagnostics->Add(json_prefix + field, error.what());
    }
  }
}

nlohmann::json InputsToJson(const std::vector<InputFile>& inputs) {
  nlohmann::json json = nlohmann::json::array();
  for (const InputFile& input : inputs) {
    json.push_back({{"path", input.json_path},
                    {"file", input.path},
                    {"content_hash", input.content_hash},
                    {"bytes", input.bytes}});
  }
  return json;
}

std::vector<std::string> ChangedInputs(const nlohmann::json& recorded, const std::vector<InputFile>& current) {
  std::map<std::string, nlohmann::json> before;  // by JSON path, then file
  if (recorded.is_array()) {
    for (const nlohmann::json& entry : recorded) {
      if (entry.is_object() && entry.contains("path") && entry.contains("file")) {
        before[entry["path"].dump() + " " + entry["file"].dump()] = entry;
      }
    }
  }
  std::vector<std::string> changes;
  for (const InputFile& input : current) {
    const std::string key = nlohmann::json(input.json_path).dump() + " " + nlohmann::json(input.path).dump();
    const auto found = before.find(key);
    if (found == before.end()) {
      changes.push_back(input.json_path + ": " + input.path + " was not an input of the recorded run");
      continue;
    }
    const nlohmann::json& entry = found->second;
    if (entry.value("content_hash", std::string()) != input.content_hash) {
      changes.push_back(input.json_path + ": " + input.path + " changed since the run (content " +
                        entry.value("content_hash", std::string("?")) + ", now " + input.content_hash + ")");
    }
    before.erase(found);
  }
  return changes;
}

std::vector<InputFile> InputsFromJson(const nlohmann::json& inputs) {
  std::vector<InputFile> files;
  if (!inputs.is_array()) return files;
  for (const nlohmann::json& entry : inputs) {
    if (!entry.is_object() || !entry.contains("path") || !entry.contains("file") || !entry.contains("content_hash") ||
        !entry["path"].is_string() || !entry["file"].is_string() || !entry["content_hash"].is_string()) {
      continue;
    }
    InputFile file;
    file.json_path = entry["path"].get<std::string>();
    file.path = entry["file"].get<std::string>();
    file.content_hash = entry["content_hash"].get<std::string>();
    if (entry.contains("bytes") && entry["bytes"].is_number_unsigned())
      file.bytes = entry["bytes"].get<std::uintmax_t>();
    files.push_back(std::move(file));
  }
  return files;
}

void RefuseChangedInputs(const nlohmann::json& manifest, const std::vector<InputFile>& current,
                         const std::string& source) {
  const nlohmann::json recorded =
      manifest.is_object() && manifest.contains("inputs") ? manifest["inputs"] : nlohmann::json::array();
  std::vector<std::string> changed = ChangedInputs(recorded, current);
  if (changed.empty()) return;
  for (std::string& message : changed) message = source + ": " + message;
  throw SpecError(changed);
}

std::string WorldHash(const nlohmann::json& world_json, const std::vector<InputFile>& inputs) {
  nlohmann::json hashed = world_json;
  for (const std::string& field : ScenarioFileFields()) {
    const nlohmann::json::json_pointer pointer(field.substr(std::string("/world").size()));
    if (!hashed.contains(pointer) || !hashed[pointer].is_string() || hashed[pointer].get<std::string>().empty())
      continue;
    const std::string file = hashed[pointer].get<std::string>();
    for (const InputFile& input : inputs) {
      if (input.path == file) {
        hashed[pointer] = input.content_hash;
        break;
      }
    }
  }
  return results::ContentHash(hashed.dump());
}

}  // namespace ridgeline::campaigns
