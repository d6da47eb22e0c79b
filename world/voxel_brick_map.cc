#include "world/voxel_brick_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace ridgeline::world {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Floor division by a power of two for possibly negative numerators.
int FloorDiv(int value, int divisor) { return value >= 0 ? value / divisor : -((-value + divisor - 1) / divisor); }

/// Occupied leaves of `tree` as index-space cubes: low corner and edge in voxels.
template <class Visit>
void ForEachOccupiedLeaf(const octomap::OcTree& tree, Visit&& visit) {
  const int depth = static_cast<int>(tree.getTreeDepth());
  const int center = 1 << (depth - 1);
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey key = it.getIndexKey();
    const int edge = 1 << (depth - static_cast<int>(it.getDepth()));
    visit(std::array<int, 3>{static_cast<int>(key[0]) - center, static_cast<int>(key[1]) - center,
                             static_cast<int>(key[2]) - center},
          edge);
  }
}

}  // namespace

std::unique_ptr<VoxelBrickMap> VoxelBrickMap::Build(const octomap::OcTree& tree) {
  std::unique_ptr<VoxelBrickMap> map(new VoxelBrickMap());
  map->resolution_m_ = tree.getResolution();
  std::array<int, 3> low{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                         std::numeric_limits<int>::max()};
  std::array<int, 3> high{std::numeric_limits<int>::min(), std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::min()};
  bool any = false;
  double bricks_met = 0.0;  // an upper bound on the bricks the leaves meet
  ForEachOccupiedLeaf(tree, [&](const std::array<int, 3>& corner, int edge) {
    any = true;
    for (std::size_t a = 0; a < 3; ++a) {
      low[a] = std::min(low[a], corner[a]);
      high[a] = std::max(high[a], corner[a] + edge - 1);
    }
    bricks_met += std::pow(static_cast<double>(edge) / kBrick + 1.0, 3.0);
  });
  if (!any) return map;
  if (bricks_met > static_cast<double>(kMaxBricks)) return nullptr;
  for (std::size_t a = 0; a < 3; ++a) {
    map->origin_voxel_[a] = FloorDiv(low[a], kBrick) * kBrick;
    map->bricks_across_[a] = (high[a] - map->origin_voxel_[a]) / kBrick + 1;
  }
  const auto columns =
      static_cast<std::size_t>(map->bricks_across_[0]) * static_cast<std::size_t>(map->bricks_across_[1]);
  if (columns > kMaxColumns) return nullptr;
  const std::array<int, 3>& origin = map->origin_voxel_;
  const int across_x = map->bricks_across_[0];

  // Bricks by (column, height); a leaf marks every brick its cube meets.
  std::unordered_map<std::uint64_t, std::int32_t> brick_of;
  auto brick_key = [across_x](int bx, int by, int bz) {
    const auto column =
        static_cast<std::uint64_t>(by) * static_cast<std::uint64_t>(across_x) + static_cast<std::uint64_t>(bx);
    return (column << 32U) | static_cast<std::uint32_t>(bz);
  };
  // Brick ranges [b0, b1] and, per brick, the leaf's voxel range within it.
  auto for_each_brick = [&](const std::array<int, 3>& corner, int edge, auto&& visit) {
    std::array<int, 3> b0{};
    std::array<int, 3> b1{};
    for (std::size_t a = 0; a < 3; ++a) {
      b0[a] = (corner[a] - origin[a]) / kBrick;
      b1[a] = (corner[a] + edge - 1 - origin[a]) / kBrick;
    }
    for (int bz = b0[2]; bz <= b1[2]; ++bz) {
      for (int by = b0[1]; by <= b1[1]; ++by) {
        for (int bx = b0[0]; bx <= b1[0]; ++bx) visit(bx, by, bz);
      }
    }
  };
  ForEachOccupiedLeaf(tree, [&](const std::array<int, 3>& corner, int edge) {
    for_each_brick(corner, edge, [&](int bx, int by, int bz) { brick_of.try_emplace(brick_key(bx, by, bz), -1); });
  });
  std::vector<std::uint64_t> keys;
  keys.reserve(brick_of.size());
  for (const auto& entry : brick_of) keys.push_back(entry.first);
  std::sort(keys.begin(), keys.end());
  map->bricks_.assign(keys.size(), Brick{});
  map->column_z_.resize(keys.size());
  map->column_brick_.resize(keys.size());
  map->column_start_.assign(columns + 1, 0);
  for (std::size_t n = 0; n < keys.size(); ++n) {
    const std::uint64_t column = keys[n] >> 32U;
    map->column_z_[n] = static_cast<std::int32_t>(keys[n] & 0xffffffffU);
    map->column_brick_[n] = static_cast<std::int32_t>(n);
    brick_of[keys[n]] = static_cast<std::int32_t>(n);
    ++map->column_start_[column + 1];
  }
  for (std::size_t c = 0; c < columns; ++c) map->column_start_[c + 1] += map->column_start_[c];

  // Each leaf sets, in every brick it meets, the bits of its sub-box.
  ForEachOccupiedLeaf(tree, [&](const std::array<int, 3>& corner, int edge) {
    for_each_brick(corner, edge, [&](int bx, int by, int bz) {
      const std::array<int, 3> brick_low{origin[0] + bx * kBrick, origin[1] + by * kBrick, origin[2] + bz * kBrick};
      std::array<int, 3> from{};
      std::array<int, 3> to{};
      for (std::size_t a = 0; a < 3; ++a) {
        from[a] = std::max(corner[a], brick_low[a]) - brick_low[a];
        to[a] = std::min(corner[a] + edge, brick_low[a] + kBrick) - brick_low[a];
      }
      const std::uint64_t row = ((std::uint64_t{1} << static_cast<unsigned>(to[0])) - 1U) &
                                ~((std::uint64_t{1} << static_cast<unsigned>(from[0])) - 1U);
      std::uint64_t layer = 0;
      for (int y = from[1]; y < to[1]; ++y) layer |= row << static_cast<unsigned>(kBrick * y);
      Brick& bits = map->bricks_[static_cast<std::size_t>(brick_of.at(brick_key(bx, by, bz)))];
      for (int z = from[2]; z < to[2]; ++z) bits[static_cast<std::size_t>(z)] |= layer;
    });
  });
  return map;
}

int VoxelBrickMap::FindBrick(int bx, int by, int bz) const {
  const std::size_t column =
      static_cast<std::size_t>(by) * static_cast<std::size_t>(bricks_across_[0]) + static_cast<std::size_t>(bx);
  for (std::uint32_t n = column_start_[column]; n < column_start_[column + 1]; ++n) {
    if (column_z_[n] == bz) return column_brick_[n];
    if (column_z_[n] > bz) break;
  }
  return -1;
}

bool VoxelBrickMap::Occupied(int i, int j, int k) const {
  if (bricks_.empty()) return false;
  const int li = i - origin_voxel_[0];
  const int lj = j - origin_voxel_[1];
  const int lk = k - origin_voxel_[2];
  if (li < 0 || lj < 0 || lk < 0 || li >= kBrick * bricks_across_[0] || lj >= kBrick * bricks_across_[1] ||
      lk >= kBrick * bricks_across_[2]) {
    return false;
  }
  const int brick = FindBrick(li / kBrick, lj / kBrick, lk / kBrick);
  if (brick < 0) return false;
  return ((bricks_[static_cast<std::size_t>(brick)][static_cast<std::size_t>(lk % kBrick)] >>
           static_cast<unsigned>((li % kBrick) + kBrick * (lj % kBrick))) &
          1U) != 0U;
}

RayHit VoxelBrickMap::CastRay(const Ray& ray) const {
  if (bricks_.empty()) return {false, kInfinity};
  // Position in the bounding box's voxel coordinates: q(t) = q0 + dq t, t in metres.
  std::array<double, 3> q0{};
  std::array<double, 3> dq{};
  std::array<double, 3> size{};
  double t_begin = 0.0;
  double t_end = ray.max_range_m;
  for (std::size_t a = 0; a < 3; ++a) {
    q0[a] = ray.origin_m[static_cast<Eigen::Index>(a)] / resolution_m_ - origin_voxel_[a];
    dq[a] = ray.direction[static_cast<Eigen::Index>(a)] / resolution_m_;
    size[a] = static_cast<double>(kBrick) * bricks_across_[a];
    if (dq[a] == 0.0) {
      if (q0[a] < 0.0 || q0[a] >= size[a]) return {false, kInfinity};
      continue;
    }
    const double t0 = -q0[a] / dq[a];
    const double t1 = (size[a] - q0[a]) / dq[a];
    t_begin = std::max(t_begin, std::min(t0, t1));
    t_end = std::min(t_end, std::max(t0, t1));
  }
  if (!(t_begin <= t_end)) return {false, kInfinity};

  // Amanatides-Woo over bricks, then over the voxels of each occupied brick.
  std::array<int, 3> brick{};
  std::array<int, 3> step{};
  std::array<double, 3> next{};
  std::array<double, 3> delta{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double q = q0[a] + dq[a] * t_begin;
    brick[a] = std::clamp(static_cast<int>(std::floor(q / kBrick)), 0, bricks_across_[a] - 1);
    step[a] = dq[a] > 0.0 ? 1 : -1;
    delta[a] = dq[a] != 0.0 ? kBrick / std::abs(dq[a]) : kInfinity;
    next[a] = dq[a] != 0.0 ? ((brick[a] + (dq[a] > 0.0 ? 1 : 0)) * kBrick - q0[a]) / dq[a] : kInfinity;
  }
  double t_low = t_begin;
  while (true) {
    const double t_high = std::min({next[0], next[1], next[2], t_end});
    const int id = FindBrick(brick[0], brick[1], brick[2]);
    if (id >= 0) {
      const Brick& bits = bricks_[static_cast<std::size_t>(id)];
      std::array<int, 3> voxel{};
      std::array<double, 3> voxel_next{};
      std::array<double, 3> voxel_delta{};
      for (std::size_t a = 0; a < 3; ++a) {
        const int first = brick[a] * kBrick;
        const double q = q0[a] + dq[a] * t_low;
        voxel[a] = std::clamp(static_cast<int>(std::floor(q)), first, first + kBrick - 1);
        voxel_delta[a] = dq[a] != 0.0 ? 1.0 / std::abs(dq[a]) : kInfinity;
        voxel_next[a] = dq[a] != 0.0 ? (voxel[a] + (dq[a] > 0.0 ? 1 : 0) - q0[a]) / dq[a] : kInfinity;
      }
      double tv_low = t_low;
      while (true) {
        const auto word = static_cast<std::size_t>(voxel[2] - brick[2] * kBrick);
        const auto bit =
            static_cast<unsigned>((voxel[0] - brick[0] * kBrick) + kBrick * (voxel[1] - brick[1] * kBrick));
        if (((bits[word] >> bit) & 1U) != 0U) return {true, std::max(tv_low, 0.0)};
        const double tv_high = std::min({voxel_next[0], voxel_next[1], voxel_next[2]});
        if (tv_high >= t_high) break;
        const std::size_t axis = voxel_next[0] < voxel_next[1] ? (voxel_next[0] < voxel_next[2] ? 0 : 2)
                                                               : (voxel_next[1] < voxel_next[2] ? 1 : 2);
        voxel[axis] += step[axis];
        voxel_next[axis] += voxel_delta[axis];
        const int first = brick[axis] * kBrick;
        if (voxel[axis] < first || voxel[axis] >= first + kBrick) break;
        tv_low = tv_high;
      }
    }
    if (t_high >= t_end) return {false, kInfinity};
    const std::size_t axis = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
    brick[axis] += step[axis];
    next[axis] += delta[axis];
    if (brick[axis] < 0 || brick[axis] >= bricks_across_[axis]) return {false, kInfinity};
    t_low = t_high;
  }
}

}  // namespace ridgeline::world
