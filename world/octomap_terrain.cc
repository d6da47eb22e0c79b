#include "world/octomap_terrain.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "world/occupancy_map.h"

namespace ridgeline::world {

void AddOctomapLayer(const TerrainSpec& terrain, HeightGrid* grid) {
  const std::unique_ptr<OccupancyMap> map = OccupancyMap::FromFile(terrain.octomap_file);
  const octomap::OcTree& tree = map->tree();
  const double h = grid->resolution_m();
  const Eigen::Vector2d origin = grid->origin_xy_m();
  std::vector<double> top(grid->heights().size(), -std::numeric_limits<double>::infinity());
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const double x = it.getX();
    const double y = it.getY();
    // Nodes whose (x, y) lies in [x - half, x + half) x [y - half, y + half);
    // bounds within 1e-6 cell of a node count as on it (OctoMap's
    // coordinates are single precision).
    constexpr double kSnap = 1e-6;
    const int i0 = std::max(0, static_cast<int>(std::ceil((x - half - origin.x()) / h - kSnap)));
    const int i1 = std::min(grid->nx() - 1, static_cast<int>(std::ceil((x + half - origin.x()) / h - kSnap)) - 1);
    const int j0 = std::max(0, static_cast<int>(std::ceil((y - half - origin.y()) / h - kSnap)));
    const int j1 = std::min(grid->ny() - 1, static_cast<int>(std::ceil((y + half - origin.y()) / h - kSnap)) - 1);
    const double voxel_top = it.getZ() + half;
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        double& value = top[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid->nx()) + static_cast<std::size_t>(i)];
        value = std::max(value, voxel_top);
      }
    }
  }
  for (int j = 0; j < grid->ny(); ++j) {
    for (int i = 0; i < grid->nx(); ++i) {
      const double value = top[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid->nx()) + static_cast<std::size_t>(i)];
      if (!std::isfinite(value)) {
        throw std::runtime_error("OctoMap " + terrain.octomap_file + ": no occupied voxel under world point (" +
                                 FormatValue(origin.x() + i * h) + ", " + FormatValue(origin.y() + j * h) +
                                 "); the scan does not cover the corridor");
      }
      grid->Node(i, j) += value;
    }
  }
}

}  // namespace ridgeline::world
