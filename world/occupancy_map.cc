#include "world/occupancy_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/huge_pages.h"
#include "world/octomap_binary_file.h"

namespace ridgeline::world {
namespace {

constexpr int kBlockCells = 16;  // cells per block side

/// Distance along the ray to where it enters the axis-aligned cube of edge
/// `edge` centred at `center` (slab method), clamped at 0.
double EntryDistance(const Ray& ray, const octomap::point3d& center, double edge) {
  double entry = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double direction = ray.direction[axis];
    if (std::abs(direction) < 1e-15) continue;
    const double low = (static_cast<double>(center(axis)) - 0.5 * edge - ray.origin_m[axis]) / direction;
    const double high = (static_cast<double>(center(axis)) + 0.5 * edge - ray.origin_m[axis]) / direction;
    entry = std::max(entry, std::min(low, high));
  }
  return entry;
}

/// Entry distance of the ray into a convex vertical prism (Cyrus-Beck), or
/// +infinity when it misses within [0, t_max].
double CastPrism(const Ray& ray, const Prism& prism, double t_max) {
  const Eigen::Vector3d& o = ray.origin_m;
  const Eigen::Vector3d& d = ray.direction;
  double t_enter = 0.0;
  double t_exit = t_max;
  auto clip = [&](double denominator, double numerator) {
    // Inside where denominator * t <= numerator.
    if (denominator == 0.0) return numerator >= 0.0;
    const double t = numerator / denominator;
    if (denominator < 0.0) {
      t_enter = std::max(t_enter, t);
    } else {
      t_exit = std::min(t_exit, t);
    }
    return t_enter <= t_exit;
  };
  if (!clip(d.z(), prism.top_z_m - o.z()) || !clip(-d.z(), o.z() - prism.base_z_m)) {
    return std::numeric_limits<double>::infinity();
  }
  const auto& polygon = prism.polygon_xy_m;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[k + 1 == n ? 0 : k + 1];
    const double nx = b.y() - a.y();  // outward normal of a CCW edge
    const double ny = a.x() - b.x();
    if (!clip(nx * d.x() + ny * d.y(), nx * (a.x() - o.x()) + ny * (a.y() - o.y()))) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return t_enter;
}

/// Walks the cells of a 2-D grid (origin, cell size, counts) that the ray's
/// x/y projection crosses for t in [t_begin, t_end]; calls visit(i, j,
/// t_low, t_high) in order until it returns true.
template <class Visit>
void WalkGrid(const Ray& ray, const Eigen::Vector2d& origin, double size, int count_x, int count_y, double t_begin,
              double t_end, Visit&& visit) {
  const double dx = ray.direction.x();
  const double dy = ray.direction.y();
  const double px = ray.origin_m.x() + dx * t_begin;
  const double py = ray.origin_m.y() + dy * t_begin;
  int i = std::clamp(static_cast<int>(std::floor((px - origin.x()) / size)), 0, count_x - 1);
  int j = std::clamp(static_cast<int>(std::floor((py - origin.y()) / size)), 0, count_y - 1);
  const int step_i = dx > 0.0 ? 1 : -1;
  const int step_j = dy > 0.0 ? 1 : -1;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const double delta_x = dx != 0.0 ? size / std::abs(dx) : kInfinity;
  const double delta_y = dy != 0.0 ? size / std::abs(dy) : kInfinity;
  double next_x = dx != 0.0 ? (origin.x() + (i + (dx > 0.0 ? 1 : 0)) * size - ray.origin_m.x()) / dx : kInfinity;
  double next_y = dy != 0.0 ? (origin.y() + (j + (dy > 0.0 ? 1 : 0)) * size - ray.origin_m.y()) / dy : kInfinity;
  double t_low = t_begin;
  while (true) {
    const double t_high = std::min({next_x, next_y, t_end});
    if (visit(i, j, t_low, t_high)) return;
    if (t_high >= t_end) return;
    if (next_x < next_y) {
      i += step_i;
      next_x += delta_x;
    } else {
      j += step_j;
      next_y += delta_y;
    }
    if (i < 0 || j < 0 || i >= count_x || j >= count_y) return;
    t_low = t_high;
  }
}

}  // namespace

OccupancyMap::OccupancyMap(const WorldSpec& spec) : OccupancyMap(BuildWorldGeometry(spec, WorldKey(spec, 0, 0))) {}

OccupancyMap::OccupancyMap(std::shared_ptr<const WorldGeometry> geometry) : geometry_(std::move(geometry)) {
  const WorldGeometry& world = *geometry_;
  const HeightGrid& grid = world.terrain;
  const double resolution = world.spec.octomap_resolution_m;
  summary_.resolution_m = resolution;
  auto voxel_top = [resolution](double z) { return std::ceil(z / resolution) * resolution; };
  cells_x_ = grid.nx() - 1;
  cells_y_ = grid.ny() - 1;
  blocks_x_ = (cells_x_ + kBlockCells - 1) / kBlockCells;
  blocks_y_ = (cells_y_ + kBlockCells - 1) / kBlockCells;
  const std::size_t cells = static_cast<std::size_t>(cells_x_) * static_cast<std::size_t>(cells_y_);
  ReserveOnHugePages(&cell_top_m_, cells);
  cell_top_m_.resize(cells);
  block_top_m_.assign(static_cast<std::size_t>(blocks_x_) * static_cast<std::size_t>(blocks_y_),
                      -std::numeric_limits<double>::infinity());
  block_obstacles_.resize(block_top_m_.size());
  for (int j = 0; j < cells_y_; ++j) {
    for (int i = 0; i < cells_x_; ++i) {
      const double top =
          voxel_top(std::max({grid.Node(i, j), grid.Node(i + 1, j), grid.Node(i, j + 1), grid.Node(i + 1, j + 1)}));
      cell_top_m_[static_cast<std::size_t>(j) * static_cast<std::size_t>(cells_x_) + static_cast<std::size_t>(i)] = top;
      double& block = block_top_m_[static_cast<std::size_t>(j / kBlockCells) * static_cast<std::size_t>(blocks_x_) +
                                   static_cast<std::size_t>(i / kBlockCells)];
      block = std::max(block, top);
    }
  }
  const double block_size = kBlockCells * grid.resolution_m();
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    const Prism& prism = world.obstacles[k];
    Eigen::Vector2d low = prism.polygon_xy_m.front();
    Eigen::Vector2d high = low;
    for (const auto& p : prism.polygon_xy_m) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    const int bi0 =
        std::clamp(static_cast<int>(std::floor((low.x() - grid.origin_xy_m().x()) / block_size)), 0, blocks_x_ - 1);
    const int bi1 =
        std::clamp(static_cast<int>(std::floor((high.x() - grid.origin_xy_m().x()) / block_size)), 0, blocks_x_ - 1);
    const int bj0 =
        std::clamp(static_cast<int>(std::floor((low.y() - grid.origin_xy_m().y()) / block_size)), 0, blocks_y_ - 1);
    const int bj1 =
        std::clamp(static_cast<int>(std::floor((high.y() - grid.origin_xy_m().y()) / block_size)), 0, blocks_y_ - 1);
    for (int bj = bj0; bj <= bj1; ++bj) {
      for (int bi = bi0; bi <= bi1; ++bi) {
        const std::size_t b =
            static_cast<std::size_t>(bj) * static_cast<std::size_t>(blocks_x_) + static_cast<std::size_t>(bi);
        block_top_m_[b] = std::max(block_top_m_[b], voxel_top(prism.top_z_m));
        block_obstacles_[b].push_back(static_cast<int>(k));
      }
    }
  }
  top_of_world_m_ = *std::max_element(block_top_m_.begin(), block_top_m_.end());
  bottom_of_world_m_ = grid.min_height_m();
}

std::unique_ptr<OccupancyMap> OccupancyMap::FromFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("OctoMap " + path + ": no such file");
  if (std::filesystem::path(path).extension() != ".bt") {
    throw std::runtime_error("OctoMap " + path + ": unsupported format (expected a binary OctoMap .bt file)");
  }
  // OctoMap's reader trusts its input; it only ever sees checked bytes. The
  // header is parsed by the check, so only the node stream goes to OctoMap,
  // through readBinaryData: readBinary would print "Reading binary octree
  // type ..." to std::cerr on every load, i.e. on every flight.
  CheckedOctomapBinary checked = ReadCheckedOctomapBinary(path);
  std::istringstream stream(std::move(checked.bytes));
  stream.seekg(static_cast<std::streamoff>(checked.data_offset));
  auto tree = std::make_unique<octomap::OcTree>(checked.resolution_m);
  if (!tree->readBinaryData(stream) || tree->size() == 0) {
    throw std::runtime_error("OctoMap " + path + ": not a valid binary OctoMap (.bt) file, or empty");
  }
  std::unique_ptr<OccupancyMap> map(new OccupancyMap());
  map->summary_.resolution_m = tree->getResolution();
  std::size_t occupied = 0;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) occupied += tree->isNodeOccupied(*it) ? 1 : 0;
  map->summary_.occupied_voxels = occupied;
  tree->getMetricMin(map->summary_.metric_min_m[0], map->summary_.metric_min_m[1], map->summary_.metric_min_m[2]);
  tree->getMetricMax(map->summary_.metric_max_m[0], map->summary_.metric_max_m[1], map->summary_.metric_max_m[2]);
  map->tree_ = std::move(tree);
  std::call_once(map->tree_built_, [] {});
  return map;
}

OccupancyMap::~OccupancyMap() = default;

bool OccupancyMap::CastTerrainCell(const Ray& ray, int i, int j, double t_low, double t_high, double* t_hit) const {
  const HeightGrid& grid = geometry_->terrain;
  const double h = grid.resolution_m();
  const double x0 = grid.origin_xy_m().x() + i * h;
  const double y0 = grid.origin_xy_m().y() + j * h;
  const double u0 = (ray.origin_m.x() - x0) / h;
  const double v0 = (ray.origin_m.y() - y0) / h;
  const double du = ray.direction.x() / h;
  const double dv = ray.direction.y() / h;
  const double h00 = grid.Node(i, j);
  const double h10 = grid.Node(i + 1, j);
  const double h01 = grid.Node(i, j + 1);
  const double h11 = grid.Node(i + 1, j + 1);
  constexpr double kEdge = 1e-9;  // barycentric slack so that no ray slips between triangles
  const double t_slack = 1e-9 * (1.0 + t_high);
  double best = std::numeric_limits<double>::infinity();
  // Triangle A (u + v <= 1): z = h00 + (h10 - h00) u + (h01 - h00) v.
  {
    const double a1 = h10 - h00;
    const double a2 = h01 - h00;
    const double c = ray.origin_m.z() - h00 - a1 * u0 - a2 * v0;
    const double k = ray.direction.z() - a1 * du - a2 * dv;
    if (k != 0.0) {
      const double t = -c / k;
      const double u = u0 + du * t;
      const double v = v0 + dv * t;
      if (t >= t_low - t_slack && t <= t_high + t_slack && u + v <= 1.0 + kEdge && u >= -kEdge && v >= -kEdge) best = t;
    }
  }
  // Triangle B (u + v >= 1): z = h11 + (h01 - h11)(1 - u) + (h10 - h11)(1 - v).
  {
    const double b1 = h01 - h11;
    const double b2 = h10 - h11;
    const double c = ray.origin_m.z() - h11 - b1 * (1.0 - u0) - b2 * (1.0 - v0);
    const double k = ray.direction.z() + b1 * du + b2 * dv;
    if (k != 0.0) {
      const double t = -c / k;
      const double u = u0 + du * t;
      const double v = v0 + dv * t;
      if (t >= t_low - t_slack && t <= t_high + t_slack && u + v >= 1.0 - kEdge && u <= 1.0 + kEdge &&
          v <= 1.0 + kEdge) {
        best = std::min(best, t);
      }
    }
  }
  if (!(best < std::numeric_limits<double>::infinity())) return false;
  *t_hit = std::max(best, 0.0);
  return true;
}

RayHit OccupancyMap::CastRay(const Ray& ray) const {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  if (!geometry_) {
    std::call_once(voxels_built_, [this] { voxels_ = VoxelBrickMap::Build(*tree_); });
    return voxels_ ? voxels_->CastRay(ray) : CastRayStock(ray);
  }
  const HeightGrid& grid = geometry_->terrain;
  const Eigen::Vector3d& o = ray.origin_m;
  const Eigen::Vector3d& d = ray.direction;
  // Clip the ray to the corridor box between the lowest terrain node and the
  // highest voxel top.
  double t_begin = 0.0;
  double t_end = ray.max_range_m;
  const Eigen::Vector3d low(grid.origin_xy_m().x(), grid.origin_xy_m().y(), bottom_of_world_m_ - 1e-9);
  const Eigen::Vector3d high(grid.max_xy_m().x(), grid.max_xy_m().y(), top_of_world_m_);
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0.0) {
      if (o[axis] < low[axis] || o[axis] > high[axis]) return {false, kInfinity};
      continue;
    }
    const double t0 = (low[axis] - o[axis]) / d[axis];
    const double t1 = (high[axis] - o[axis]) / d[axis];
    t_begin = std::max(t_begin, std::min(t0, t1));
    t_end = std::min(t_end, std::max(t0, t1));
  }
  if (t_begin > t_end) return {false, kInfinity};

  double best = kInfinity;
  const double block_size = kBlockCells * grid.resolution_m();
  WalkGrid(
      ray, grid.origin_xy_m(), block_size, blocks_x_, blocks_y_, t_begin, t_end,
      [&](int bi, int bj, double tb_low, double tb_high) {
        if (tb_low > best) return true;
        const std::size_t b =
            static_cast<std::size_t>(bj) * static_cast<std::size_t>(blocks_x_) + static_cast<std::size_t>(bi);
        const double lowest_z = o.z() + d.z() * (d.z() < 0.0 ? tb_high : tb_low);
        if (lowest_z > block_top_m_[b]) return false;
        for (const int k : block_obstacles_[b]) {
          best = std::min(
              best, CastPrism(ray, geometry_->obstacles[static_cast<std::size_t>(k)], std::min(best, ray.max_range_m)));
        }
        const Eigen::Vector2d block_origin = grid.origin_xy_m() + block_size * Eigen::Vector2d(bi, bj);
        const int count_x = std::min(kBlockCells, cells_x_ - bi * kBlockCells);
        const int count_y = std::min(kBlockCells, cells_y_ - bj * kBlockCells);
        bool terrain_hit = false;
        WalkGrid(ray, block_origin, grid.resolution_m(), count_x, count_y, tb_low, std::min(tb_high, best),
                 [&](int ci, int cj, double tc_low, double tc_high) {
                   const int i = bi * kBlockCells + ci;
                   const int j = bj * kBlockCells + cj;
                   const double cell_lowest_z = o.z() + d.z() * (d.z() < 0.0 ? tc_high : tc_low);
                   if (cell_lowest_z > cell_top_m_[static_cast<std::size_t>(j) * static_cast<std::size_t>(cells_x_) +
                                                   static_cast<std::size_t>(i)]) {
                     return false;
                   }
                   double t = 0.0;
                   if (CastTerrainCell(ray, i, j, tc_low, tc_high, &t) && t < best) {
                     best = t;
                     terrain_hit = true;
                     return true;
                   }
                   return false;
                 });
        return terrain_hit || best <= tb_high;
      });
  if (!(best <= ray.max_range_m)) return {false, kInfinity};
  return {true, best};
}

RayHit OccupancyMap::CastRayStock(const Ray& ray) const {
  const octomap::OcTree& map = tree();
  const octomap::point3d origin(static_cast<float>(ray.origin_m.x()), static_cast<float>(ray.origin_m.y()),
                                static_cast<float>(ray.origin_m.z()));
  const octomap::point3d direction(static_cast<float>(ray.direction.x()), static_cast<float>(ray.direction.y()),
                                   static_cast<float>(ray.direction.z()));
  octomap::point3d end;
  if (!map.castRay(origin, direction, end, /*ignoreUnknownCells=*/true, ray.max_range_m)) {
    return {false, std::numeric_limits<double>::infinity()};
  }
  const double range = EntryDistance(ray, end, map.getResolution());
  if (range > ray.max_range_m) return {false, std::numeric_limits<double>::infinity()};
  return {true, range};
}

const octomap::OcTree& OccupancyMap::tree() const {
  std::call_once(tree_built_, [this] { BuildTree(); });
  return *tree_;
}

void OccupancyMap::BuildTree() const {
  const WorldGeometry& world = *geometry_;
  const HeightGrid& grid = world.terrain;
  const double resolution = world.spec.octomap_resolution_m;
  tree_ = std::make_unique<octomap::OcTree>(resolution);
  const float occupied = tree_->getClampingThresMaxLog();
  // Voxel k spans [k res, (k + 1) res) on each axis; a bound within 1e-6
  // voxel of a boundary counts as on it (coordToKey's 1/res product
  // misplaces bounds that lie on the grid).
  constexpr double kSnap = 1e-6;
  auto first_index = [&](double low) { return static_cast<long>(std::floor(low / resolution + kSnap)); };
  auto last_index = [&](double high) { return static_cast<long>(std::ceil(high / resolution - kSnap)) - 1; };
  // The built rectangle: the extent, or the part of it a region build holds.
  const double built_x_low = std::max(world.spec.x_range_m[0], grid.origin_xy_m().x());
  const double built_x_high = std::min(world.spec.x_range_m[1], grid.max_xy_m().x());
  const double built_y_low = std::max(world.spec.y_range_m[0], grid.origin_xy_m().y());
  const double built_y_high = std::min(world.spec.y_range_m[1], grid.max_xy_m().y());
  const FieldErrors keys = OctreeKeyRangeErrors(world.spec, {{built_x_low, built_y_low}, {built_x_high, built_y_high}});
  if (!keys.empty()) {
    throw std::runtime_error("the built world reaches beyond the OctoMap's key range, so it has no OcTree: " +
                             keys.front().path + ": " + keys.front().message);
  }
  const long kx0 = first_index(built_x_low);
  const long kx1 = last_index(built_x_high);
  const long ky0 = first_index(built_y_low);
  const long ky1 = last_index(built_y_high);
  const long columns_x = kx1 - kx0 + 1;
  const long columns_y = ky1 - ky0 + 1;
  // Top voxel of each column: the highest cell top and obstacle top over its footprint.
  std::vector<long> top(static_cast<std::size_t>(columns_x * columns_y));
  const double h = grid.resolution_m();
  for (long cy = 0; cy < columns_y; ++cy) {
    const double y_low = static_cast<double>(ky0 + cy) * resolution;
    const int j0 = std::clamp(static_cast<int>(std::floor((y_low - grid.origin_xy_m().y()) / h)), 0, cells_y_ - 1);
    const int j1 =
        std::clamp(static_cast<int>(std::floor((y_low + resolution - grid.origin_xy_m().y()) / h)), 0, cells_y_ - 1);
    for (long cx = 0; cx < columns_x; ++cx) {
      const double x_low = static_cast<double>(kx0 + cx) * resolution;
      const int i0 = std::clamp(static_cast<int>(std::floor((x_low - grid.origin_xy_m().x()) / h)), 0, cells_x_ - 1);
      const int i1 =
          std::clamp(static_cast<int>(std::floor((x_low + resolution - grid.origin_xy_m().x()) / h)), 0, cells_x_ - 1);
      double surface = -std::numeric_limits<double>::infinity();
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          surface =
              std::max({surface, grid.Node(i, j), grid.Node(i + 1, j), grid.Node(i, j + 1), grid.Node(i + 1, j + 1)});
        }
      }
      if (world.flat) surface = world.spec.ground_height_m;
      top[static_cast<std::size_t>(cy * columns_x + cx)] = last_index(surface);
    }
  }
  for (const Prism& prism : world.obstacles) {
    Eigen::Vector2d low = prism.polygon_xy_m.front();
    Eigen::Vector2d high = low;
    for (const auto& p : prism.polygon_xy_m) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    for (long kx = std::max(kx0, first_index(low.x())); kx <= std::min(kx1, last_index(high.x())); ++kx) {
      for (long ky = std::max(ky0, first_index(low.y())); ky <= std::min(ky1, last_index(high.y())); ++ky) {
        // The column meets the footprint if the footprint contains a point of
        // the column square: test the square's centre and corners, and the
        // polygon's vertices inside the square.
        const double x_low = static_cast<double>(kx) * resolution;
        const double y_low = static_cast<double>(ky) * resolution;
        bool meets = prism.Contains(x_low + 0.5 * resolution, y_low + 0.5 * resolution);
        for (int c = 0; c < 4 && !meets; ++c) {
          meets = prism.Contains(x_low + (c & 1) * resolution, y_low + (c >> 1) * resolution);
        }
        for (const auto& p : prism.polygon_xy_m) {
          meets =
              meets || (p.x() >= x_low && p.x() <= x_low + resolution && p.y() >= y_low && p.y() <= y_low + resolution);
        }
        if (!meets) continue;
        long& column = top[static_cast<std::size_t>((ky - ky0) * columns_x + (kx - kx0))];
        column = std::max(column, last_index(prism.top_z_m));
      }
    }
  }
  // Fill each column from its top voxel down to one below the lowest
  // neighbouring top, so no ray slips sideways between columns.
  std::size_t count = 0;
  for (long cy = 0; cy < columns_y; ++cy) {
    for (long cx = 0; cx < columns_x; ++cx) {
      const long own = top[static_cast<std::size_t>(cy * columns_x + cx)];
      long lowest = own;
      if (cx > 0) lowest = std::min(lowest, top[static_cast<std::size_t>(cy * columns_x + cx - 1)]);
      if (cx + 1 < columns_x) lowest = std::min(lowest, top[static_cast<std::size_t>(cy * columns_x + cx + 1)]);
      if (cy > 0) lowest = std::min(lowest, top[static_cast<std::size_t>((cy - 1) * columns_x + cx)]);
      if (cy + 1 < columns_y) lowest = std::min(lowest, top[static_cast<std::size_t>((cy + 1) * columns_x + cx)]);
      for (long kz = std::min(lowest, own); kz <= own; ++kz) {
        const octomap::OcTreeKey key = tree_->coordToKey((static_cast<double>(kx0 + cx) + 0.5) * resolution,
                                                         (static_cast<double>(ky0 + cy) + 0.5) * resolution,
                                                         (static_cast<double>(kz) + 0.5) * resolution);
        tree_->setNodeValue(key, occupied, /*lazy_eval=*/true);
        ++count;
      }
    }
  }
  tree_->updateInnerOccupancy();
  summary_.occupied_voxels = count;
}

}  // namespace ridgeline::world
