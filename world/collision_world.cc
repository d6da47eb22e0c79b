#include "world/collision_world.h"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ridgeline::world {
namespace {

btVector3 ToBullet(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Reports whether any contact point has non-positive distance.
struct TouchCallback : btCollisionWorld::ContactResultCallback {
  bool touched = false;
  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (point.getDistance() <= 0.0) touched = true;
    return 0.0;
  }
};

}  // namespace

CollisionWorld::CollisionWorld(const WorldSpec& spec) : spec_(spec) {
  configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(configuration_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  world_ = std::make_unique<btCollisionWorld>(dispatcher_.get(), broadphase_.get(),
                                              configuration_.get());

  auto add = [this](std::unique_ptr<btCollisionShape> shape, const btTransform& transform) {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(transform);
    world_->addCollisionObject(object.get());
    shapes_.push_back(std::move(shape));
    objects_.push_back(std::move(object));
  };

  add(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), spec.ground_height_m),
      btTransform::getIdentity());
  // Boxes are triangle meshes: Bullet's ray test against a triangle is
  // analytic, whereas its GJK ray cast against a btBoxShape misses grazing
  // rays by centimetres (seen: a ray 2.3 cm clear of a box edge reported as
  // hitting its top).
  for (const BoxObstacle& box : spec.boxes) {
    const Eigen::Vector3d center(box.center_xy_m.x(), box.center_xy_m.y(),
                                 spec.ground_height_m + 0.5 * box.size_m.z());
    const Eigen::Vector3d half = 0.5 * box.size_m;
    auto corner = [&](int index) {
      return ToBullet(center + Eigen::Vector3d((index & 1) ? half.x() : -half.x(),
                                               (index & 2) ? half.y() : -half.y(),
                                               (index & 4) ? half.z() : -half.z()));
    };
    static constexpr int kFaces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                         {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    auto mesh = std::make_unique<btTriangleMesh>();
    for (const auto& face : kFaces) {
      mesh->addTriangle(corner(face[0]), corner(face[1]), corner(face[2]));
      mesh->addTriangle(corner(face[0]), corner(face[2]), corner(face[3]));
    }
    auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), /*useQuantizedAabbCompression=*/true);
    meshes_.push_back(std::move(mesh));
    add(std::move(shape), btTransform::getIdentity());
  }
  world_->updateAabbs();
}

CollisionWorld::~CollisionWorld() {
  for (auto& object : objects_) world_->removeCollisionObject(object.get());
}

RayHit CollisionWorld::CastRay(const Ray& ray) const {
  const btVector3 from = ToBullet(ray.origin_m);
  const btVector3 to = ToBullet(ray.origin_m + ray.direction * ray.max_range_m);
  btCollisionWorld::ClosestRayResultCallback callback(from, to);
  world_->rayTest(from, to, callback);
  if (!callback.hasHit()) return {false, std::numeric_limits<double>::infinity()};
  return {true, callback.m_closestHitFraction * ray.max_range_m};
}

double CollisionWorld::SurfaceHeightAt(double x_m, double y_m) const {
  double height = spec_.ground_height_m;
  for (const BoxObstacle& box : spec_.boxes) {
    const Eigen::Vector2d offset = (Eigen::Vector2d(x_m, y_m) - box.center_xy_m).cwiseAbs();
    if (offset.x() <= 0.5 * box.size_m.x() && offset.y() <= 0.5 * box.size_m.y()) {
      height = std::max(height, spec_.ground_height_m + box.size_m.z());
    }
  }
  return height;
}

bool CollisionWorld::Touches(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& half_extents_m) const {
  btBoxShape shape(ToBullet(half_extents_m));
  shape.setMargin(0.0);
  btCollisionObject probe;
  probe.setCollisionShape(&shape);
  btMatrix3x3 basis(rotation(0, 0), rotation(0, 1), rotation(0, 2), rotation(1, 0),
                    rotation(1, 1), rotation(1, 2), rotation(2, 0), rotation(2, 1),
                    rotation(2, 2));
  probe.setWorldTransform(btTransform(basis, ToBullet(center_m)));
  TouchCallback callback;
  world_->contactTest(&probe, callback);
  return callback.touched;
}

double CollisionWorld::ClosestDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                                       const Eigen::Vector3d& half_extents_m) const {
  // Ground: the lowest corner is sum_j |R(2, j)| h_j below the centre.
  const double reach = std::abs(rotation(2, 0)) * half_extents_m.x() + std::abs(rotation(2, 1)) * half_extents_m.y() +
                       std::abs(rotation(2, 2)) * half_extents_m.z();
  double distance = std::max(0.0, center_m.z() - reach - spec_.ground_height_m);
  btBoxShape probe(ToBullet(half_extents_m));
  probe.setMargin(0.0);
  const btMatrix3x3 basis(rotation(0, 0), rotation(0, 1), rotation(0, 2), rotation(1, 0), rotation(1, 1),
                          rotation(1, 2), rotation(2, 0), rotation(2, 1), rotation(2, 2));
  const btTransform probe_transform(basis, ToBullet(center_m));
  for (const BoxObstacle& box : spec_.boxes) {
    btBoxShape obstacle(btVector3(box.size_m.x() / 2.0, box.size_m.y() / 2.0, box.size_m.z() / 2.0));
    obstacle.setMargin(0.0);
    btTransform obstacle_transform;
    obstacle_transform.setIdentity();
    obstacle_transform.setOrigin(
        btVector3(box.center_xy_m.x(), box.center_xy_m.y(), spec_.ground_height_m + box.size_m.z() / 2.0));
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver penetration;
    btGjkPairDetector detector(&probe, &obstacle, &simplex, &penetration);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = probe_transform;
    input.m_transformB = obstacle_transform;
    btPointCollector output;
    detector.getClosestPoints(input, output, nullptr);
    if (output.m_hasResult) distance = std::min(distance, std::max(0.0, static_cast<double>(output.m_distance)));
  }
  return distance;
}

}  // namespace ridgeline::world
