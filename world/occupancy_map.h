#pragma once
/// @file
/// The voxelised world the rangefinder sees: an OctoMap built from a world,
/// with a fast, exact ray query.

#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "world/ray.h"
#include "world/voxel_brick_map.h"
#include "world/world_geometry.h"
#include "world/world_spec.h"

namespace octomap {
class OcTree;
}

namespace ridgeline::world {

/// Statistics of a map build.
struct OccupancyMapSummary {
  std::size_t occupied_voxels = 0;  ///< Leaf voxels marked occupied (0 until the tree is built).
  double resolution_m = 0.0;        ///< Voxel edge [m].
  /// Box of the tree's nodes, world ENU (OcTree::getMetricMin/Max) [m]; a
  /// map from a file only, else zero.
  std::array<double, 3> metric_min_m{0.0, 0.0, 0.0};
  std::array<double, 3> metric_max_m{0.0, 0.0, 0.0};  ///< See metric_min_m [m].
};

/// The rangefinder's world: voxels at spec.octomap_resolution_m, queried
/// through a two-level voxel column hierarchy and refined exactly.
///
/// Voxelisation: every heightfield cell owns a column of voxels up to the
/// voxel that holds the cell's highest node (conservative: piecewise-linear
/// triangles peak at their nodes), and blocks of 16 x 16 cells hold the
/// highest voxel of their cells and of the obstacles over them. The
/// OctoMap OcTree (for export and the stock castRay) is built from the same
/// column tops, lazily, on the first tree() call.
///
/// CastRay walks the blocks and then the cells along the ray (2-D DDA),
/// skipping every block and cell whose top voxel lies below the ray, and in
/// each remaining cell intersects the ray with that cell's two heightfield
/// triangles and the block's obstacle prisms (Cyrus-Beck). The returned
/// range is thus the exact range to the world's geometry (to double
/// rounding), which satisfies |range - exact| <= one voxel edge for every
/// ray; a map loaded from a .bt file has no exact geometry and answers with
/// the entry distance into the first occupied voxel of its OcTree's leaves
/// (VoxelBrickMap: the voxels stock OcTree::castRay visits, found by a
/// bricked 3-D DDA instead of a tree search per voxel; a tree too large for
/// VoxelBrickMap's limits is queried with stock castRay). The voxel copy is
/// made on the first CastRay, so loading a scan as terrain does not pay for it.
class OccupancyMap {
 public:
  /// Voxelises `spec` with the seed of WorldKey(spec, 0, 0). `spec` must be valid.
  explicit OccupancyMap(const WorldSpec& spec);
  /// Voxelises a resolved world (shared with its CollisionWorld).
  explicit OccupancyMap(std::shared_ptr<const WorldGeometry> geometry);
  /// A voxel-only world from an OctoMap binary (.bt) file.
  /// @throws std::runtime_error naming the file when missing or not a valid .bt.
  static std::unique_ptr<OccupancyMap> FromFile(const std::string& path);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  /// First surface along `ray` within its range (see the class comment).
  RayHit CastRay(const Ray& ray) const;

  /// The same query through stock OcTree::castRay (first occupied voxel,
  /// unknown space free) plus the slab entry distance into that voxel.
  RayHit CastRayStock(const Ray& ray) const;

  /// The OcTree (for export and inspection), built on first use; owned by this map.
  const octomap::OcTree& tree() const;
  /// Summary; occupied_voxels is filled once tree() has been built.
  const OccupancyMapSummary& summary() const { return summary_; }
  /// The resolved world, or null for a map loaded from a file.
  const WorldGeometry* geometry() const { return geometry_.get(); }

 private:
  OccupancyMap() = default;
  void BuildTree() const;
  bool CastTerrainCell(const Ray& ray, int i, int j, double t_low, double t_high, double* t_hit) const;

  std::shared_ptr<const WorldGeometry> geometry_;
  // Column hierarchy over the heightfield cells.
  int cells_x_ = 0;
  int cells_y_ = 0;
  int blocks_x_ = 0;
  int blocks_y_ = 0;
  double top_of_world_m_ = 0.0;                    // highest voxel top anywhere [m]
  double bottom_of_world_m_ = 0.0;                 // lowest terrain node [m]
  std::vector<double> cell_top_m_;                 // top of each cell's highest voxel [m]
  std::vector<double> block_top_m_;                // top of each block's highest voxel, obstacles included [m]
  std::vector<std::vector<int>> block_obstacles_;  // obstacle indices whose footprint box meets the block

  // The leaves of a map loaded from a file, built on the first CastRay; null past its limits.
  mutable std::once_flag voxels_built_;
  mutable std::unique_ptr<VoxelBrickMap> voxels_;

  mutable std::once_flag tree_built_;
  mutable std::unique_ptr<octomap::OcTree> tree_;
  mutable OccupancyMapSummary summary_;
};

}  // namespace ridgeline::world
