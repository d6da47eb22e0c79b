#include "world/collision_world.h"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletCollision/CollisionShapes/btTriangleShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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

/// GJK distance from a box to every triangle handed to it.
struct DistanceCallback : btTriangleCallback {
  const btBoxShape* box = nullptr;
  btTransform box_transform;
  btTransform triangle_transform;  // shape-local -> world
  double best = 0.0;
  bool clamp = true;  ///< Penetration counts as 0 (ClosestDistance); else as minus its depth (SignedDistance).
  btVector3 box_min;  ///< World AABB of the box.
  btVector3 box_max;
  void processTriangle(btVector3* triangle, int, int) override {
    const btVector3 a = triangle_transform(triangle[0]);
    const btVector3 b = triangle_transform(triangle[1]);
    const btVector3 c = triangle_transform(triangle[2]);
    // The gap between the two AABBs bounds the distance from below: a
    // triangle farther than the best so far cannot lower it (exact pruning).
    double gap_squared = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double low = std::min({a[k], b[k], c[k]});
      const double high = std::max({a[k], b[k], c[k]});
      const double gap = std::max({0.0, low - box_max[k], box_min[k] - high});
      gap_squared += gap * gap;
    }
    if (gap_squared > 0.0 && (best <= 0.0 || gap_squared > best * best)) return;
    btTriangleShape shape(a, b, c);
    shape.setMargin(0.0);
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver penetration;
    btGjkPairDetector detector(box, &shape, &simplex, &penetration);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = box_transform;
    input.m_transformB.setIdentity();
    input.m_maximumDistanceSquared = best * best * 1.0001 + 1e-12;
    btPointCollector result;
    detector.getClosestPoints(input, result, nullptr);
    if (!result.m_hasResult) return;
    const double distance = static_cast<double>(result.m_distance);
    best = std::min(best, clamp ? std::max(0.0, distance) : distance);
  }
};

}  // namespace

CollisionWorld::CollisionWorld(const WorldSpec& spec)
    : CollisionWorld(BuildWorldGeometry(spec, WorldKey(spec, 0, 0))) {}

/// The Bullet objects of a world.
struct CollisionWorld::Bullet {
  explicit Bullet(const WorldGeometry& scene);
  ~Bullet();
  Bullet(const Bullet&) = delete;
  Bullet& operator=(const Bullet&) = delete;

  std::unique_ptr<btCollisionConfiguration> configuration;
  std::unique_ptr<btDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btCollisionWorld> world;
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
};

CollisionWorld::CollisionWorld(std::shared_ptr<const WorldGeometry> geometry) : geometry_(std::move(geometry)) {}

CollisionWorld::~CollisionWorld() = default;

const CollisionWorld::Bullet& CollisionWorld::bullet() const {
  std::call_once(bullet_built_, [this] { bullet_ = std::make_unique<Bullet>(*geometry_); });
  return *bullet_;
}

CollisionWorld::Bullet::Bullet(const WorldGeometry& scene) {
  configuration = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(configuration.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  world = std::make_unique<btCollisionWorld>(dispatcher.get(), broadphase.get(), configuration.get());

  auto add = [this](std::unique_ptr<btCollisionShape> shape, const btTransform& transform) {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(transform);
    world->addCollisionObject(object.get());
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(object));
  };
  if (scene.flat) {
    add(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), scene.spec.ground_height_m),
        btTransform::getIdentity());
  } else {
    // Bullet centres the heightfield on its local origin: x, y on the grid's
    // middle, z halfway between the height bounds. The heights array is owned
    // by the shared geometry, which outlives the shape.
    const HeightGrid& grid = scene.terrain;
    const double low = grid.min_height_m();
    const double high = grid.max_height_m();
    auto shape = std::make_unique<btHeightfieldTerrainShape>(grid.nx(), grid.ny(), grid.heights().data(), low, high,
                                                             /*upAxis=*/2, /*flipQuadEdges=*/false);
    shape->setLocalScaling(btVector3(grid.resolution_m(), grid.resolution_m(), 1.0));
    shape->setMargin(0.0);
    const Eigen::Vector2d middle = 0.5 * (grid.origin_xy_m() + grid.max_xy_m());
    btTransform transform = btTransform::getIdentity();
    transform.setOrigin(btVector3(middle.x(), middle.y(), 0.5 * (low + high)));
    add(std::move(shape), transform);
  }
  // Obstacles are triangle meshes: Bullet's ray test against a triangle is
  // analytic, whereas its GJK ray cast against a btBoxShape or
  // btCylinderShape misses grazing rays by centimetres (seen: a ray 2.3 cm
  // clear of a box edge reported as hitting its top).
  //
  // Bullet's triangle ray test also accepts hits up to 1e-4 |N| / |edge|
  // outside a triangle's edges (btTriangleRaycastCallback's edge
  // tolerance), about 1e-4 of the triangle's size. Faces are therefore split
  // into triangles no longer than kMaxTriangleEdge, which bounds that slack
  // to ~2e-5 m.
  constexpr double kMaxTriangleEdge = 0.2;
  auto add_quad = [](btTriangleMesh* mesh, const btVector3& a, const btVector3& b, const btVector3& c,
                     const btVector3& d) {
    // Bilinear patch a-b-c-d (planar here) in n x m sub-quads.
    const int n =
        std::max(1, static_cast<int>(std::ceil(std::max((b - a).length(), (c - d).length()) / kMaxTriangleEdge)));
    const int m =
        std::max(1, static_cast<int>(std::ceil(std::max((d - a).length(), (c - b).length()) / kMaxTriangleEdge)));
    auto point = [&](int i, int j) {
      const double s = static_cast<double>(i) / n;
      const double t = static_cast<double>(j) / m;
      return (a * (1.0 - s) + b * s) * (1.0 - t) + (d * (1.0 - s) + c * s) * t;
    };
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < n; ++i) {
        mesh->addTriangle(point(i, j), point(i + 1, j), point(i + 1, j + 1));
        mesh->addTriangle(point(i, j), point(i + 1, j + 1), point(i, j + 1));
      }
    }
  };
  for (const Prism& prism : scene.obstacles) {
    auto mesh = std::make_unique<btTriangleMesh>();
    const auto& polygon = prism.polygon_xy_m;
    const std::size_t n = polygon.size();
    auto top = [&](std::size_t k) { return btVector3(polygon[k % n].x(), polygon[k % n].y(), prism.top_z_m); };
    auto bottom = [&](std::size_t k) { return btVector3(polygon[k % n].x(), polygon[k % n].y(), prism.base_z_m); };
    for (std::size_t k = 0; k < n; ++k) add_quad(mesh.get(), bottom(k), bottom(k + 1), top(k + 1), top(k));
    if (n == 4) {
      add_quad(mesh.get(), top(0), top(1), top(2), top(3));
      add_quad(mesh.get(), bottom(0), bottom(3), bottom(2), bottom(1));
    } else {
      const btVector3 top_center(prism.center_xy_m.x(), prism.center_xy_m.y(), prism.top_z_m);
      const btVector3 bottom_center(prism.center_xy_m.x(), prism.center_xy_m.y(), prism.base_z_m);
      for (std::size_t k = 0; k < n; ++k) {
        mesh->addTriangle(top_center, top(k), top(k + 1));
        mesh->addTriangle(bottom_center, bottom(k + 1), bottom(k));
      }
    }
    auto shape = std::make_unique<btBvhTriangleMeshShape>(mesh.get(), /*useQuantizedAabbCompression=*/true);
    meshes.push_back(std::move(mesh));
    add(std::move(shape), btTransform::getIdentity());
  }
  world->updateAabbs();
}

CollisionWorld::Bullet::~Bullet() {
  for (auto& object : objects) world->removeCollisionObject(object.get());
}

RayHit CollisionWorld::CastRay(const Ray& ray) const {
  const btVector3 from = ToBullet(ray.origin_m);
  const btVector3 to = ToBullet(ray.origin_m + ray.direction * ray.max_range_m);
  btCollisionWorld::ClosestRayResultCallback callback(from, to);
  bullet().world->rayTest(from, to, callback);
  if (!callback.hasHit()) return {false, std::numeric_limits<double>::infinity()};
  return {true, callback.m_closestHitFraction * ray.max_range_m};
}

double CollisionWorld::SurfaceHeightAt(double x_m, double y_m) const { return geometry_->SurfaceHeightAt(x_m, y_m); }

bool CollisionWorld::Touches(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& half_extents_m) const {
  btBoxShape shape(ToBullet(half_extents_m));
  shape.setMargin(0.0);
  btCollisionObject probe;
  probe.setCollisionShape(&shape);
  btMatrix3x3 basis(rotation(0, 0), rotation(0, 1), rotation(0, 2), rotation(1, 0), rotation(1, 1), rotation(1, 2),
                    rotation(2, 0), rotation(2, 1), rotation(2, 2));
  probe.setWorldTransform(btTransform(basis, ToBullet(center_m)));
  TouchCallback callback;
  bullet().world->contactTest(&probe, callback);
  return callback.touched;
}

double CollisionWorld::ClosestDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                                       const Eigen::Vector3d& half_extents_m, double max_distance_m) const {
  return BoxDistance(center_m, rotation, half_extents_m, max_distance_m, /*clamp=*/true);
}

double CollisionWorld::SignedDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                                      const Eigen::Vector3d& half_extents_m, double max_distance_m) const {
  return BoxDistance(center_m, rotation, half_extents_m, max_distance_m, /*clamp=*/false);
}

double CollisionWorld::BoxDistance(const Eigen::Vector3d& center_m, const Eigen::Matrix3d& rotation,
                                   const Eigen::Vector3d& half_extents_m, double max_distance_m, bool clamp) const {
  btBoxShape box(ToBullet(half_extents_m));
  box.setMargin(0.0);
  const btMatrix3x3 basis(rotation(0, 0), rotation(0, 1), rotation(0, 2), rotation(1, 0), rotation(1, 1),
                          rotation(1, 2), rotation(2, 0), rotation(2, 1), rotation(2, 2));
  DistanceCallback callback;
  callback.box = &box;
  callback.box_transform = btTransform(basis, ToBullet(center_m));
  callback.best = max_distance_m;
  callback.clamp = clamp;
  box.getAabb(callback.box_transform, callback.box_min, callback.box_max);
  const btVector3 pad(max_distance_m, max_distance_m, max_distance_m);
  const btVector3 query_min = callback.box_min - pad;
  const btVector3 query_max = callback.box_max + pad;
  for (const auto& object : bullet().objects) {
    const btCollisionShape* shape = object->getCollisionShape();
    if (shape->getShapeType() == STATIC_PLANE_PROXYTYPE) {
      // Lowest corner of the box above the plane z = ground.
      double lowest = center_m.z();
      for (int k = 0; k < 3; ++k) lowest -= std::abs(rotation(2, k)) * half_extents_m[k];
      const double above = lowest - geometry_->spec.ground_height_m;
      callback.best = std::min(callback.best, clamp ? std::max(0.0, above) : above);
      continue;
    }
    const btTransform& transform = object->getWorldTransform();
    btVector3 object_min;
    btVector3 object_max;
    shape->getAabb(transform, object_min, object_max);
    if (!TestAabbAgainstAabb2(query_min, query_max, object_min, object_max)) continue;
    callback.triangle_transform = transform;
    const btTransform inverse = transform.inverse();
    // Shapes here carry only translations, so the AABB maps by its corners.
    const btVector3 local_min = inverse(query_min);
    const btVector3 local_max = inverse(query_max);
    static_cast<const btConcaveShape*>(shape)->processAllTriangles(&callback, local_min, local_max);
  }
  return callback.best;
}

}  // namespace ridgeline::world
