#include "world/octomap_terrain.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "world/occupancy_map.h"

namespace ridgeline::world {
namespace {

/// 1-D squared distance transform (Felzenszwalb and Huttenlocher 2012) of
/// f over 0..n-1: d[q] = min_p (q - p)^2 + f[p], and the minimising p in
/// arg[q] (-1 where every f is infinite).
void DistanceTransform1d(const std::vector<double>& f, std::vector<double>* d, std::vector<int>* arg) {
  const int n = static_cast<int>(f.size());
  std::vector<int> v(f.size());
  std::vector<double> z(f.size() + 1);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[static_cast<std::size_t>(q)])) continue;
    double s = -kInfinity;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[static_cast<std::size_t>(q)] + 1.0 * q * q) - (f[static_cast<std::size_t>(p)] + 1.0 * p * p)) /
          (2.0 * (q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -kInfinity : s;
    z[static_cast<std::size_t>(k) + 1] = kInfinity;
  }
  d->assign(f.size(), kInfinity);
  arg->assign(f.size(), -1);
  if (k < 0) return;
  int segment = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(segment) + 1] < q) ++segment;
    const int p = v[static_cast<std::size_t>(segment)];
    (*d)[static_cast<std::size_t>(q)] = 1.0 * (q - p) * (q - p) + f[static_cast<std::size_t>(p)];
    (*arg)[static_cast<std::size_t>(q)] = p;
  }
}

/// Fills the non-finite entries of `top` (nx x ny, x fastest) from the
/// nearest finite one; see AddOctomapLayer for the rules. Returns how many.
std::size_t FillHoles(const TerrainSpec& terrain, const HeightGrid& grid, std::vector<double>* top) {
  const auto nx = static_cast<std::size_t>(grid.nx());
  const auto ny = static_cast<std::size_t>(grid.ny());
  const std::size_t holes =
      static_cast<std::size_t>(std::count_if(top->begin(), top->end(), [](double v) { return !std::isfinite(v); }));
  if (holes == 0) return 0;
  const double h = grid.resolution_m();
  const Eigen::Vector2d& origin = grid.origin_xy_m();
  const double fraction = static_cast<double>(holes) / static_cast<double>(top->size());
  if (fraction > terrain.octomap_max_hole_fraction) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", fraction);
    throw std::runtime_error("OctoMap " + terrain.octomap_file + ": " + std::to_string(holes) + " of the corridor's " +
                             std::to_string(top->size()) + " heightfield nodes (fraction " + text +
                             ") lie under no occupied voxel, more than terrain/octomap_max_hole_fraction = " +
                             FormatValue(terrain.octomap_max_hole_fraction) + "; the scan does not cover the corridor");
  }
  // Pass 1 along x (each row), pass 2 along y (each column) on the squared
  // distances of pass 1: the nearest covered node of every node, exactly.
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> row_distance(top->size());
  std::vector<int> row_nearest(top->size());
  std::vector<double> f(nx);
  std::vector<double> d;
  std::vector<int> arg;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) f[i] = std::isfinite((*top)[j * nx + i]) ? 0.0 : kInfinity;
    DistanceTransform1d(f, &d, &arg);
    for (std::size_t i = 0; i < nx; ++i) {
      row_distance[j * nx + i] = d[i];
      row_nearest[j * nx + i] = arg[i];
    }
  }
  std::vector<double> column(ny);
  const std::vector<double> scan_top = *top;
  std::size_t filled = 0;
  for (std::size_t i = 0; i < nx; ++i) {
    for (std::size_t j = 0; j < ny; ++j) column[j] = row_distance[j * nx + i];
    DistanceTransform1d(column, &d, &arg);
    for (std::size_t j = 0; j < ny; ++j) {
      double& value = (*top)[j * nx + i];
      if (std::isfinite(value)) continue;
      const double distance_m = std::sqrt(d[j]) * h;
      if (arg[j] < 0 || !(distance_m <= terrain.octomap_fill_radius_m * (1.0 + 1e-12))) {
        throw std::runtime_error(
            "OctoMap " + terrain.octomap_file + ": no occupied voxel under world point (" +
            FormatValue(origin.x() + static_cast<double>(i) * h) + ", " +
            FormatValue(origin.y() + static_cast<double>(j) * h) + ") nor within terrain/octomap_fill_radius_m = " +
            FormatValue(terrain.octomap_fill_radius_m) + " m of it; the scan does not cover the corridor");
      }
      const auto source_row = static_cast<std::size_t>(arg[j]);
      const auto source_column = static_cast<std::size_t>(row_nearest[source_row * nx + i]);
      value = scan_top[source_row * nx + source_column];
      ++filled;
    }
  }
  return filled;
}

}  // namespace

std::size_t AddOctomapLayer(const TerrainSpec& terrain, HeightGrid* grid) {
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
        double& value =
            top[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid->nx()) + static_cast<std::size_t>(i)];
        value = std::max(value, voxel_top);
      }
    }
  }
  const std::size_t filled = FillHoles(terrain, *grid, &top);
  for (int j = 0; j < grid->ny(); ++j) {
    for (int i = 0; i < grid->nx(); ++i) {
      grid->Node(i, j) +=
          top[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid->nx()) + static_cast<std::size_t>(i)];
    }
  }
  return filled;
}

}  // namespace ridgeline::world
