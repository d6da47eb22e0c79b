#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "campaigns/atomic_file.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/directory_lock.h"
#include "campaigns/input_files.h"
#include "campaigns/spec_json.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "results/json_input.h"
#include "sim/world_extent.h"
#include "world/collision_world.h"
#include "world/occupancy_map.h"
#include "world/world_export.h"
#include "world/world_geometry.h"

namespace ridgeline::cli {
namespace {

/// Refuses a build of `region` of `world` beyond the limits of a world and
/// its OcTree (world::BuildLimitErrors), naming the file and JSON path.
void ThrowIfBeyondLimits(const std::string& path, const std::string& world_path, const world::WorldSpec& world,
                         const world::BuildRegion& region) {
  campaigns::SpecDiagnostics diagnostics(path);
  diagnostics.AddAll(world_path, world::BuildLimitErrors(world, region, true));
  if (!diagnostics.empty()) throw campaigns::SpecError(diagnostics.messages());
}

/// The world of SPEC: a campaign spec's scenario.world, or a bare world spec.
/// `world_path` receives the world's JSON path in the file ("/scenario/world" or "");
/// `region` what is built: with build "mission_reach", the base scenario's
/// reach for a campaign spec and the whole extent for a bare world spec
/// (which has no mission). Either must also fit the OcTree written as map.bt.
world::WorldSpec LoadWorld(const std::string& path, std::uint64_t* campaign_seed, std::string* world_path,
                           std::optional<world::BuildRegion>* region) {
  std::ifstream in(path);
  if (!in) throw campaigns::SpecError({path + ": cannot open file"});
  std::error_code size_error;
  const auto bytes = std::filesystem::file_size(path, size_error);
  if (!size_error && bytes > static_cast<std::uintmax_t>(limits::kMaxSpecFileBytes)) {
    throw campaigns::SpecError({path + ": size " + std::to_string(bytes) + " bytes; the limit is " +
                                std::to_string(limits::kMaxSpecFileBytes) +
                                " (limits::kMaxSpecFileBytes, docs/campaign-spec.md#limits)"});
  }
  nlohmann::json document;
  try {
    document = results::ParseJson(in);
  } catch (const results::JsonInputError& error) {
    throw campaigns::SpecError({path + ": not valid JSON: " + error.what()});
  }
  if (document.is_object() && document.contains("scenario")) {
    const campaigns::CampaignSpec spec = campaigns::ParseCampaignSpec(document, path);
    *campaign_seed = spec.seed;
    *world_path = "/scenario/world";
    const sim::ScenarioSpec& scenario = spec.variants.front().scenario;
    *region = sim::MissionBuildRegion(scenario);
    if (*region) ThrowIfBeyondLimits(path, *world_path, scenario.world, **region);
    return scenario.world;
  }
  world::WorldSpec world;
  campaigns::SpecDiagnostics diagnostics(path);
  campaigns::ReadJson(document, "", &diagnostics, world);
  if (diagnostics.empty()) diagnostics.AddAll("", world.Validate());
  if (!diagnostics.empty()) throw campaigns::SpecError(diagnostics.messages());
  // Named files resolve against the spec's folder, as in a campaign spec.
  std::string base_directory = std::filesystem::path(path).parent_path().string();
  if (base_directory.empty()) base_directory = ".";
  world.terrain.dem_file = campaigns::ResolveInputPath(world.terrain.dem_file, base_directory);
  world.terrain.octomap_file = campaigns::ResolveInputPath(world.terrain.octomap_file, base_directory);
  if (!world.terrain.dem_file.empty())
    campaigns::ReadInputFile(world.terrain.dem_file, "/terrain/dem_file", &diagnostics);
  if (!world.terrain.octomap_file.empty()) {
    campaigns::ReadInputFile(world.terrain.octomap_file, "/terrain/octomap_file", &diagnostics);
  }
  if (diagnostics.empty() && world.build == world::WorldBuild::kMissionReach) {
    ThrowIfBeyondLimits(path, "", world, world.Extent());
  }
  if (diagnostics.empty()) campaigns::CheckWorldFiles(world, "", &diagnostics);
  if (!diagnostics.empty()) throw campaigns::SpecError(diagnostics.messages());
  return world;
}

}  // namespace

namespace {

constexpr OptionSpec kWorldOptions[] = {
    {"out", "DIR", "directory to write (required)"},
    {"seed", "S", "world seed [-] (default: the spec's)"},
    {"flight", "K", "flight index [-] for a world drawn per flight (default 0)"},
    {"force", nullptr, "overwrite a non-empty DIR"},
};

}  // namespace

const CommandSpec kWorldSpec{
    "world", "SPEC --out DIR [options]",
    "Build the world of a campaign or world spec; write preview.png, heightmap.png, mesh.ply, map.bt\n"
    "and world.json with its content hash.",
    kWorldOptions, "ridgeline world campaigns/specs/undulating.json --out out/world --flight 2"};

int WorldCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kWorldSpec);
  const std::string spec_path = RequireOneSpec(line.positionals(), "world");
  const std::optional<std::string> out = line.Value("out");
  if (!out) throw UsageError("world: --out DIR is required");
  std::uint64_t campaign_seed = 0;
  std::string world_path;
  std::optional<world::BuildRegion> region;
  world::WorldSpec spec = LoadWorld(spec_path, &campaign_seed, &world_path, &region);
  if (line.Has("seed")) {
    spec.seed = static_cast<std::uint64_t>(line.Integer("seed", 0, 0, std::numeric_limits<long long>::max()));
    spec.seed_per_flight = false;
  }
  const auto flight = static_cast<std::uint64_t>(line.Integer("flight", 0, 0, 1'000'000'000));
  const std::filesystem::path directory(*out);
  if (std::filesystem::exists(directory) && !std::filesystem::is_empty(directory) && !line.Has("force")) {
    std::cerr << "ridgeline: world: " << directory.string() << " is not empty (use --force to overwrite)\n";
    return kExitCannotCreate;
  }
  // The world first: a refused input leaves no directory behind.
  std::shared_ptr<const world::WorldGeometry> geometry;
  try {
    geometry =
        world::BuildWorldGeometry(spec, world::WorldKey(spec, campaign_seed, flight), region ? &*region : nullptr);
  } catch (const std::runtime_error& failure) {
    throw campaigns::SpecError({spec_path + ": " + world_path + "/terrain: " + failure.what()});
  }
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    std::cerr << "ridgeline: world: cannot create " << directory.string() << ": " << error.message() << "\n";
    return kExitCannotCreate;
  }
  const world::OccupancyMap map(geometry);
  try {  // a write that fails (disk full, permission) is exit 73, not an internal error
    const campaigns::DirectoryLock lock(directory);
    world::WriteShadedReliefPng(*geometry, (directory / "preview.png").string());
    double min_height = 0.0;
    double max_height = 0.0;
    world::WriteHeightmapPng(*geometry, (directory / "heightmap.png").string(), &min_height, &max_height);
    world::WriteMeshPly(*geometry, (directory / "mesh.ply").string());
    world::WriteOctomapBt(map, (directory / "map.bt").string());

    nlohmann::json record;
    record["content_hash"] = FormatContentHash(world::WorldContentHash(*geometry));
    record["world_key"] = geometry->world_key;
    record["spec"] = campaigns::ToJson(spec);
    record["heightfield"] = {
        {"nx", geometry->terrain.nx()},
        {"ny", geometry->terrain.ny()},
        {"resolution_m", geometry->terrain.resolution_m()},
        {"origin_xy_m", {geometry->terrain.origin_xy_m().x(), geometry->terrain.origin_xy_m().y()}},
        {"min_height_m", geometry->terrain.min_height_m()},
        {"max_height_m", geometry->terrain.max_height_m()}};
    record["heightmap_png"] = {
        {"file", "heightmap.png"},
        {"min_height_m", min_height},
        {"max_height_m", max_height},
        {"meaning", "z = min_height_m + value * (max_height_m - min_height_m) / 65535; row 0 is north (y max)"}};
    nlohmann::json obstacles = nlohmann::json::array();
    for (const world::Prism& prism : geometry->obstacles) {
      nlohmann::json polygon = nlohmann::json::array();
      for (const auto& p : prism.polygon_xy_m) polygon.push_back({p.x(), p.y()});
      obstacles.push_back({{"kind", std::string(EnumName(prism.kind))},
                           {"base_z_m", prism.base_z_m},
                           {"top_z_m", prism.top_z_m},
                           {"footprint_xy_m", polygon}});
    }
    record["obstacles"] = obstacles;
    record["random_obstacles"] = {{"requested", geometry->summary.random_obstacles_requested},
                                  {"placed", geometry->summary.random_obstacles_placed}};
    record["octomap"] = {{"file", "map.bt"},
                         {"resolution_m", map.summary().resolution_m},
                         {"occupied_voxels", map.summary().occupied_voxels}};
    if (!spec.terrain.dem_file.empty()) {
      record["dem"] = {{"file", spec.terrain.dem_file},
                       {"reprojected", geometry->summary.dem_reprojected},
                       {"local_crs", geometry->summary.dem_local_crs}};
    }
    if (!spec.terrain.octomap_file.empty()) {
      const double nodes = static_cast<double>(geometry->terrain.heights().size());
      record["scan"] = {{"file", spec.terrain.octomap_file},
                        {"nodes", geometry->terrain.heights().size()},
                        {"filled_nodes", geometry->summary.scan_nodes_filled},
                        {"filled_fraction", static_cast<double>(geometry->summary.scan_nodes_filled) / nodes},
                        {"max_hole_fraction", spec.terrain.octomap_max_hole_fraction},
                        {"fill_radius_m", spec.terrain.octomap_fill_radius_m}};
    }
    record["files"] = {"preview.png", "heightmap.png", "mesh.ply", "map.bt", "world.json"};
    campaigns::WriteFileAtomically((directory / "world.json").string(), record.dump(2) + "\n");
    std::cout << "world " << record["content_hash"].get<std::string>() << ": " << geometry->terrain.nx() << " x "
              << geometry->terrain.ny() << " heightfield, " << geometry->obstacles.size() << " obstacles, "
              << map.summary().occupied_voxels << " voxels -> " << directory.string() << "\n";
  } catch (const std::runtime_error& write_error) {
    std::cerr << "ridgeline: world: " << write_error.what() << "\n";
    return kExitCannotCreate;
  }
  return 0;
}

}  // namespace ridgeline::cli
