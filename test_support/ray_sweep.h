#pragma once
/// @file
/// Ray sweeps that compare the rangefinder's map against the exact Bullet
/// geometry: the watertightness and accuracy checks, and the ray sets the
/// benchmark times.

#include <cstdint>
#include <vector>

#include "world/collision_world.h"
#include "world/occupancy_map.h"
#include "world/ray.h"

namespace ridgeline::world {

/// Random rays pointing down and tilted up to 45 degrees from a point 0.5 to
/// 3 m above the surface (never inside an obstacle); a third aim within 0.1 m of an obstacle's
/// footprint edge (when the world has obstacles). Deterministic in `seed`.
std::vector<Ray> MakeSweepRays(const WorldGeometry& world, std::size_t count, std::uint64_t seed);

/// Rays as the flight loop asks for them: 400 per simulated second from a
/// vehicle flying the corridor's centre line at 1 m/s, 1.9 m above the
/// surface, tilted by a slowly varying attitude of up to 10 degrees.
std::vector<Ray> MakeFlightLoopRays(const WorldGeometry& world, std::size_t count, std::uint64_t seed);

/// Errors of one ray query against the exact geometry, over a sweep.
struct SweepErrors {
  std::size_t compared = 0;        ///< Rays with an exact hit and not grazing.
  std::size_t leaks = 0;           ///< Exact hit, but the query missed or read more than one voxel long.
  std::size_t over_one_voxel = 0;  ///< |range - exact| > voxel edge (leaks included).
  double p50_m = 0.0;              ///< Median |range - exact| [m].
  double p99_m = 0.0;              ///< 99th percentile [m].
  double max_m = 0.0;              ///< Largest [m].
};

/// Result of comparing the map's queries with Bullet's on one ray set.
struct SweepSummary {
  std::size_t rays = 0;        ///< Rays cast.
  std::size_t exact_hits = 0;  ///< Rays on which Bullet reports a hit.
  /// Rays on which ours and Bullet disagree by more than a voxel but agree
  /// once the origin moves by 50 um: rays grazing an edge within Bullet's own
  /// triangle edge tolerance (see collision_world.cc). Excluded from errors.
  std::size_t grazing = 0;
  SweepErrors ours;   ///< OccupancyMap::CastRay.
  SweepErrors stock;  ///< OccupancyMap::CastRayStock (OcTree::castRay); only when requested.
};

/// Casts every ray through Bullet, our query and (when `with_stock`) the
/// stock OcTree::castRay, and summarises the errors.
SweepSummary CompareRays(const CollisionWorld& exact, const OccupancyMap& map, const std::vector<Ray>& rays,
                         bool with_stock);

}  // namespace ridgeline::world
