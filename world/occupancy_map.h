#pragma once
/// @file
/// The voxelised world the rangefinder sees: an OctoMap built from a WorldSpec.

#include <memory>

#include "world/ray.h"
#include "world/world_spec.h"

namespace octomap {
class OcTree;
}

namespace ridgeline::world {

/// Statistics of a map build.
struct OccupancyMapSummary {
  std::size_t occupied_voxels = 0;  ///< Leaf voxels marked occupied.
  double resolution_m = 0.0;        ///< Voxel edge [m].
};

/// An OctoMap OcTree holding every voxel that intersects a solid of the world.
///
/// Watertight by construction: the ground is a complete one-voxel layer under
/// the corridor and each box is filled with every voxel its closed volume
/// touches, so a ray that reaches a surface must first enter an occupied
/// voxel. The reported range is where the ray enters that voxel (not the
/// voxel centre), so it never exceeds the exact range by more than rounding
/// and undershoots it by at most one voxel diagonal along the ray.
class OccupancyMap {
 public:
  /// Voxelises `spec` at spec.octomap_resolution_m. `spec` must be valid.
  explicit OccupancyMap(const WorldSpec& spec);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  /// First occupied voxel along `ray` within its range. Unknown space is free.
  RayHit CastRay(const Ray& ray) const;

  /// The underlying tree (for export and inspection); owned by this map.
  const octomap::OcTree& tree() const { return *tree_; }
  const OccupancyMapSummary& summary() const { return summary_; }

 private:
  std::unique_ptr<octomap::OcTree> tree_;
  OccupancyMapSummary summary_;
};

}  // namespace ridgeline::world
