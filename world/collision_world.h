#pragma once
/// @file
/// The exact geometry of a world, as a Bullet collision world (double precision).

#include <Eigen/Core>
#include <memory>
#include <mutex>

#include "world/ray.h"
#include "world/world_geometry.h"
#include "world/world_spec.h"

namespace ridgeline::world {

/// Exact ground truth for clearance, crash detection and rangefinder checks.
///
/// Owns its Bullet objects, built on the first query that needs them
/// (CastRay, Touches, ClosestDistance, SignedDistance): a flight whose
/// clearance and crash checks are decided by the surface heights alone never
/// pays for them. Queries are const and thread-safe only if Bullet's are:
/// each flight owns its own CollisionWorld, so they are never shared.
class CollisionWorld {
 public:
  /// Builds the Bullet world for `spec` with the seed of WorldKey(spec, 0, 0).
  /// `spec` must be valid (Validate() empty).
  explicit CollisionWorld(const WorldSpec& spec);
  /// The Bullet world of a resolved world, built on first use: the terrain
  /// as a btHeightfieldTerrainShape over the corridor (a btStaticPlaneShape
  /// when flat), each obstacle prism as a triangle mesh.
  explicit CollisionWorld(std::shared_ptr<const WorldGeometry> geometry);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Exact first intersection of `ray` with the ground or an obstacle.
  RayHit CastRay(const Ray& ray) const;

  /// Height of the top surface under (x, y): the highest of the terrain and
  /// any obstacle covering the point, world z [m] (exact: the terrain is
  /// evaluated on the heightfield's own triangles).
  double SurfaceHeightAt(double x_m, double y_m) const;

  /// True when an axis-aligned box centred at `center_m` with half extents
  /// `half_extents_m` (world frame, rotated by `rotation` body->world) touches
  /// or penetrates the ground or an obstacle.
  bool Touches(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
               const Eigen::Vector3d& half_extents_m) const;

  /// Closest distance [m] from the box (centre, rotation body->world, half
  /// extents) to any surface: 0 when touching or penetrating, `max_distance_m`
  /// when nothing is closer than that. Computed with Bullet's GJK against the
  /// terrain and obstacle triangles near the box (relative error ~1e-6).
  double ClosestDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                         const Eigen::Vector3d& half_extents_m, double max_distance_m = 100.0) const;

  /// Signed distance [m] from the box to the world: ClosestDistance when
  /// apart, minus the penetration depth (the shortest translation that
  /// separates the box from the deepest-penetrated surface triangle, Bullet's
  /// GJK-EPA; exact for the flat ground plane) when it penetrates;
  /// `max_distance_m` when nothing is closer than that.
  double SignedDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                        const Eigen::Vector3d& half_extents_m, double max_distance_m) const;

  const WorldSpec& spec() const { return geometry_->spec; }
  const WorldGeometry& geometry() const { return *geometry_; }
  const std::shared_ptr<const WorldGeometry>& shared_geometry() const { return geometry_; }

 private:
  double BoxDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& half_extents_m, double max_distance_m, bool clamp) const;

  struct Bullet;
  const Bullet& bullet() const;

  std::shared_ptr<const WorldGeometry> geometry_;
  mutable std::once_flag bullet_built_;
  mutable std::unique_ptr<Bullet> bullet_;
};

}  // namespace ridgeline::world
