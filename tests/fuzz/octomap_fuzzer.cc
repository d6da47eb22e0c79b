// libFuzzer harness: a .bt file -> OccupancyMap::FromFile (header and tree
// checks, then OctoMap's reader) -> AddOctomapLayer onto a small grid.
// Contract checked: refusal only by std::runtime_error naming the file; an
// accepted map has a positive resolution; no crash, hang or UB.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "tests/fuzz/fuzz_support.h"
#include "world/occupancy_map.h"
#include "world/octomap_terrain.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridgeline;
  static const std::string path = (fuzz::ScratchDirectory() / "scan.bt").string();
  fuzz::WriteBytes(path, data, size);
  try {
    const auto map = world::OccupancyMap::FromFile(path);
    fuzz::Check(map->summary().resolution_m > 0.0 && std::isfinite(map->summary().resolution_m));
  } catch (const std::runtime_error& error) {
    fuzz::Check(std::string(error.what()).find(path) != std::string::npos);
    return 0;
  }
  world::TerrainSpec terrain;
  terrain.octomap_file = path;
  world::HeightGrid grid(Eigen::Vector2d(-1.0, -1.0), 0.25, 9, 9, 0.0);
  try {
    world::AddOctomapLayer(terrain, &grid);
    for (const double height : grid.heights()) fuzz::Check(std::isfinite(height));
  } catch (const std::runtime_error& error) {
    fuzz::Check(std::string(error.what()).find(path) != std::string::npos);
  }
  return 0;
}
