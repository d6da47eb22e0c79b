#pragma once
/// @file
/// A world resolved from its spec and seed: the terrain heightfield and the
/// placed obstacles, shared by the exact (Bullet) and voxel (OctoMap) views.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "world/world_spec.h"

namespace ridgeline::world {

/// A regular grid of terrain heights, triangulated exactly as Bullet's
/// btHeightfieldTerrainShape does by default: cell (i, j) with local
/// coordinates u, v in [0, 1] is split along u + v = 1 into the triangles
/// (00, 01, 10) and (10, 01, 11).
class HeightGrid {
 public:
  HeightGrid() = default;
  /// Grid of `nx` x `ny` nodes at origin + (i, j) * resolution, all at `height`.
  HeightGrid(const Eigen::Vector2d& origin_xy_m, double resolution_m, int nx, int ny, double height_m);

  /// Height of the triangulated surface at (x, y) [m]; points outside the
  /// grid take the height of the nearest edge cell's plane.
  double HeightAt(double x_m, double y_m) const;
  double Node(int i, int j) const {
    return heights_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
  }
  double& Node(int i, int j) {
    return heights_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
  }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector2d& origin_xy_m() const { return origin_xy_m_; }
  Eigen::Vector2d max_xy_m() const { return origin_xy_m_ + resolution_m_ * Eigen::Vector2d(nx_ - 1, ny_ - 1); }
  const std::vector<double>& heights() const { return heights_; }
  double min_height_m() const;
  double max_height_m() const;

 private:
  Eigen::Vector2d origin_xy_m_ = Eigen::Vector2d::Zero();
  double resolution_m_ = 1.0;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<double> heights_;  // row-major, x fastest (Bullet's layout)
};

/// An obstacle as a convex vertical prism: a counter-clockwise polygon in
/// x/y extruded from base_z_m to top_z_m. Boxes and walls have 4 sides,
/// cylinders `sides` sides.
struct Prism {
  ObstacleKind kind = ObstacleKind::kBox;     ///< Shape it was made from.
  std::vector<Eigen::Vector2d> polygon_xy_m;  ///< Footprint vertices, CCW, world x/y [m].
  double base_z_m = 0.0;                      ///< Bottom, at the lowest terrain under the footprint, world z [m].
  double top_z_m = 0.0;                       ///< Top face, world z [m].
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();  ///< Footprint centroid [m].
  double bounding_radius_m = 0.0;  ///< Radius of a circle about center holding the footprint [m].

  /// True when (x, y) lies inside or on the footprint.
  bool Contains(double x_m, double y_m) const;
};

/// Counts from building a world.
struct WorldGeometrySummary {
  std::size_t random_obstacles_requested = 0;  ///< Sum of the random sets' counts.
  std::size_t random_obstacles_placed = 0;     ///< Placed without overlap (<= requested).
  std::size_t scan_nodes_filled =
      0;  ///< Heightfield nodes under no occupied voxel of terrain.octomap_file, filled from the nearest covered node.
  std::size_t obstacles_outside_build =
      0;  ///< Obstacles of the spec whose footprint lies outside the built region (not built) [-].
  bool dem_reprojected = false;  ///< terrain.dem_file was geographic and warped to dem_local_crs.
  std::string dem_local_crs;     ///< PROJ string of that local transverse Mercator; empty when not reprojected.
};

/// The resolved world. Immutable once built; shared by CollisionWorld and OccupancyMap.
struct WorldGeometry {
  WorldSpec spec;                ///< The spec it was built from.
  std::uint64_t world_key = 0;   ///< RandomStream key the layers and placements drew from.
  bool flat = true;              ///< True when the terrain is the plane z = ground_height_m.
  HeightGrid terrain;            ///< Heightfield over the corridor (constant when flat).
  std::vector<Prism> obstacles;  ///< Explicit then random obstacles.
  WorldGeometrySummary summary;

  /// Highest of the terrain and any obstacle top at (x, y), world z [m].
  double SurfaceHeightAt(double x_m, double y_m) const;
};

/// The key a world's random draws use: StreamKey(spec.seed, 0, "world"), or
/// StreamKey(campaign_seed, flight_index, "world") when spec.seed_per_flight.
std::uint64_t WorldKey(const WorldSpec& spec, std::uint64_t campaign_seed, std::uint64_t flight_index);

/// Builds the world of `spec` (which must be valid) with the random draws of `world_key`.
///
/// With `region`, only the part of the extent it covers is built: the
/// heightfield holds the nodes of the extent's own grid (origin x_range_m[0],
/// y_range_m[0], step terrain.resolution_m) from the last node at or below
/// region.low_m to the first at or above region.high_m, within the extent;
/// procedural layers give those nodes the values the whole-extent build gives
/// them, bit for bit. Obstacles are placed (random draws included) as for the
/// whole extent; those whose footprint's bounding box misses the built
/// rectangle are dropped (summary.obstacles_outside_build), and the base of
/// one that straddles its edge is the lowest built terrain under it. A DEM's
/// dem_subtract_minimum takes the minimum over the built nodes.
/// @throws std::runtime_error when terrain.dem_file or terrain.octomap_file cannot be read,
/// cannot be reprojected or does not cover the built region (world/dem_raster.h, world/octomap_terrain.h).
std::shared_ptr<const WorldGeometry> BuildWorldGeometry(const WorldSpec& spec, std::uint64_t world_key,
                                                        const BuildRegion* region = nullptr);

/// FNV-1a over the world's grid (node counts, resolution, origin), voxel
/// edge, ceiling, heights and obstacle footprints and heights: equal for
/// equal worlds. Computed on each call (a pass over every node), not when the
/// world is built.
std::uint64_t WorldContentHash(const WorldGeometry& world);

/// 2-D gradient (Perlin) noise in about [-1, 1], 0 on integer lattice points,
/// seeded by `seed`.
double GradientNoise(double x, double y, std::uint64_t seed);

}  // namespace ridgeline::world
