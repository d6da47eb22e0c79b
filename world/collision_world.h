#pragma once
/// @file
/// The exact geometry of a world, as a Bullet collision world (double precision).

#include <Eigen/Core>
#include <memory>

#include "world/ray.h"
#include "world/world_spec.h"

class btCollisionWorld;
class btCollisionShape;
class btCollisionObject;
class btCollisionConfiguration;
class btBroadphaseInterface;
class btDispatcher;
class btTriangleMesh;

namespace ridgeline::world {

/// Exact ground truth for clearance, crash detection and rangefinder checks.
///
/// Owns its Bullet objects. Queries are const and thread-safe only if Bullet's
/// are: each flight owns its own CollisionWorld, so they are never shared.
class CollisionWorld {
 public:
  /// Builds the Bullet world for `spec`. `spec` must be valid (Validate() empty).
  explicit CollisionWorld(const WorldSpec& spec);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Exact first intersection of `ray` with the ground or an obstacle.
  RayHit CastRay(const Ray& ray) const;

  /// Height of the top surface under (x, y): the highest of the ground and any
  /// box covering the point, world z [m].
  double SurfaceHeightAt(double x_m, double y_m) const;

  /// True when an axis-aligned box centred at `center_m` with half extents
  /// `half_extents_m` (world frame, rotated by `rotation` body->world) touches
  /// or penetrates the ground or an obstacle.
  bool Touches(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
               const Eigen::Vector3d& half_extents_m) const;

  /// Closest distance between that box (as in Touches) and the ground or any
  /// obstacle [m]; 0 when touching or penetrating. The ground part is exact
  /// (lowest corner above the plane); obstacles use Bullet's GJK on the two
  /// convex boxes (double precision, zero margins).
  double ClosestDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                         const Eigen::Vector3d& half_extents_m) const;

  const WorldSpec& spec() const { return spec_; }

 private:
  WorldSpec spec_;
  std::unique_ptr<btCollisionConfiguration> configuration_;
  std::unique_ptr<btDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
};

}  // namespace ridgeline::world
