#pragma once
/// @file
/// The occupied leaves of an OctoMap OcTree as a flat, bricked voxel set with
/// a 3-D DDA ray query.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "world/ray.h"

namespace octomap {
class OcTree;
}

namespace ridgeline::world {

/// Every occupied leaf of an OcTree (a pruned leaf of edge 2^k r stands for
/// its 8^k finest voxels), stored as bricks of 8 x 8 x 8 voxels of edge r =
/// tree resolution, in voxel index space: voxel (i, j, k) is OctoMap's key
/// (i, j, k) + 2^15 and spans [i r, (i + 1) r) x [j r, (j + 1) r) x
/// [k r, (k + 1) r) in world coordinates. Bricks are found through a 2-D grid of
/// brick columns over the occupied bounding box, each column listing its
/// occupied bricks by height.
///
/// CastRay is an Amanatides-Woo traversal: over the bricks of the bounding
/// box, then over the voxels of each occupied brick the ray crosses. It
/// returns the distance at which the ray enters its first occupied voxel
/// (0 when the origin lies in one), in double precision, which is what
/// OcTree::castRay (unknown space free) returns as a voxel centre, converted
/// to an entry distance: the two agree to one voxel on every ray but those
/// that graze a voxel face within float rounding of OctoMap's own traversal.
///
/// Memory: 64 bytes per occupied brick plus 4 bytes per brick column of the
/// bounding box. Build refuses a tree whose leaves meet more than
/// kMaxBricks bricks or whose bounding box has more than kMaxColumns
/// columns (a few huge pruned leaves can span OctoMap's whole 2^16-voxel
/// key range); OccupancyMap then queries that tree with stock castRay.
class VoxelBrickMap {
 public:
  static constexpr std::size_t kMaxBricks = std::size_t{1} << 22U;   ///< 4 Mi bricks: 256 MiB of bits [-].
  static constexpr std::size_t kMaxColumns = std::size_t{1} << 24U;  ///< 16 Mi columns: 64 MiB of offsets [-].

  /// The occupied leaves of `tree`, or null when they exceed kMaxBricks or kMaxColumns.
  static std::unique_ptr<VoxelBrickMap> Build(const octomap::OcTree& tree);

  /// First occupied voxel along `ray` within ray.max_range_m (entry distance).
  RayHit CastRay(const Ray& ray) const;

  /// True when voxel (i, j, k) (index space, see the class comment) is occupied.
  bool Occupied(int i, int j, int k) const;

  /// Occupied bricks held [-].
  std::size_t brick_count() const { return bricks_.size(); }

 private:
  VoxelBrickMap() = default;
  static constexpr int kBrick = 8;                  // voxels per brick edge
  using Brick = std::array<std::uint64_t, kBrick>;  // word z, bit x + 8 y

  /// Brick index at brick column (bx, by), height bz, or -1 when empty.
  int FindBrick(int bx, int by, int bz) const;

  double resolution_m_ = 0.0;
  std::array<int, 3> origin_voxel_{};        // key-space index of the bounding box's low corner (brick aligned)
  std::array<int, 3> bricks_across_{};       // brick counts along x, y, z
  std::vector<std::uint32_t> column_start_;  // CSR offsets into column_z_ / column_brick_, one per column + 1
  std::vector<std::int32_t> column_z_;       // brick heights of each column, ascending
  std::vector<std::int32_t> column_brick_;   // their indices into bricks_
  std::vector<Brick> bricks_;
};

}  // namespace ridgeline::world
