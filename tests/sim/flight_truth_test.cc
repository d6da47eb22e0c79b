// The flight loop's truth queries (sim/flight_truth.h) against the
// Bullet queries they replace: Bullet's downward rayTest for the clearance
// and Bullet's contactTest for the crash check, on rough terrain with boxes,
// walls and poles.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "core/random_stream.h"
#include "sim/flight_truth.h"
#include "test_support/rotor_terrain.h"
#include "world/world_geometry.h"

namespace ridgeline::campaigns {
namespace {

world::WorldSpec RoughWorld() {
  world::WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 28.0);
  spec.y_range_m = Eigen::Vector2d(-4.0, 4.0);
  spec.ceiling_m = 10.0;
  spec.octomap_resolution_m = 0.05;
  spec.seed = 7;
  spec.terrain.resolution_m = 0.1;
  spec.terrain.fbm.push_back({1.0, 6.0, 4, 0.5, 2.0});
  spec.terrain.ridged.push_back({0.3, 2.0, 2, 0.5, 2.0});
  const struct {
    world::ObstacleKind kind;
    Eigen::Vector3d min;
    Eigen::Vector3d max;
  } sets[] = {{world::ObstacleKind::kBox, {0.3, 0.3, 0.2}, {1.2, 1.2, 0.8}},
              {world::ObstacleKind::kWall, {0.1, 1.0, 0.5}, {0.3, 4.0, 1.5}},
              {world::ObstacleKind::kCylinder, {0.05, 0.0, 0.5}, {0.3, 0.0, 3.0}}};
  for (const auto& set : sets) {
    world::RandomObstacles obstacles;
    obstacles.kind = set.kind;
    obstacles.per_100m = 20.0;
    obstacles.size_min_m = set.min;
    obstacles.size_max_m = set.max;
    obstacles.max_yaw_deg = 30.0;
    spec.random_obstacles.push_back(obstacles);
  }
  return spec;
}

double BulletClearance(const world::CollisionWorld& collision, const Eigen::Vector3d& position) {
  world::Ray down;
  down.origin_m = position;
  down.direction = -Eigen::Vector3d::UnitZ();
  down.max_range_m = 1000.0;
  const world::RayHit hit = collision.CastRay(down);
  return hit.hit ? hit.range_m : std::numeric_limits<double>::infinity();
}

/// Horizontal distance from (x, y) to the nearest heightfield triangle edge
/// (cell sides and both diagonals, whichever the triangulation uses) [m].
double DistanceToTerrainEdge(const world::HeightGrid& grid, double x, double y) {
  const double h = grid.resolution_m();
  const double u = (x - grid.origin_xy_m().x()) / h;
  const double v = (y - grid.origin_xy_m().y()) / h;
  const double fu = u - std::floor(u);
  const double fv = v - std::floor(v);
  const double sides = std::min({fu, 1.0 - fu, fv, 1.0 - fv});
  const double diagonals = std::min(std::abs(fu - fv), std::abs(fu + fv - 1.0)) / std::sqrt(2.0);
  return h * std::min(sides, diagonals);
}

/// Horizontal distance from (x, y) to the nearest footprint edge of any obstacle [m].
double DistanceToObstacleEdge(const world::WorldGeometry& geometry, double x, double y) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d p(x, y);
  for (const world::Prism& prism : geometry.obstacles) {
    const auto& polygon = prism.polygon_xy_m;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Eigen::Vector2d a = polygon[k];
      const Eigen::Vector2d b = polygon[(k + 1) % polygon.size()];
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
  }
  return best;
}

Eigen::Matrix3d RandomAttitude(RandomStream* random, double max_tilt_rad) {
  const double yaw = random->Uniform(-M_PI, M_PI);
  const double roll = random->Uniform(-max_tilt_rad, max_tilt_rad);
  const double pitch = random->Uniform(-max_tilt_rad, max_tilt_rad);
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(FlightTruthTest, GivenRoughTerrainAndObstaclesWhenClearanceIsAskedThenItIsBulletsDownwardRayTo1e9) {
  // Given a rough world with obstacles and its Bullet view,
  const world::WorldSpec spec = RoughWorld();
  const auto geometry = world::BuildWorldGeometry(spec, world::WorldKey(spec, 0, 0));
  ASSERT_GT(geometry->obstacles.size(), 10u);
  const world::CollisionWorld collision(geometry);
  sim::FlightTruth truth(collision, Eigen::Vector3d(0.352, 0.352, 0.06));
  RandomStream random(11, 0, "test.clearance");
  // when the clearance is asked at points above the surface, off the corridor and inside obstacles,
  int compared = 0;
  int near_edges = 0;
  int over_obstacles = 0;
  for (int n = 0; n < 20000; ++n) {
    const double x = random.Uniform(-3.0, 29.0);
    const double y = random.Uniform(-5.0, 5.0);
    const double surface = geometry->SurfaceHeightAt(x, y);
    const double z = n % 10 == 0 ? surface - random.Uniform(0.0, 0.3) : surface + random.Uniform(0.001, 6.0);
    const Eigen::Vector3d position(x, y, z);
    const double expected = BulletClearance(collision, position);
    const double actual = truth.Clearance(position);
    // then it equals Bullet's ray to 1e-9 m, except within Bullet's edge
    // tolerance (1e-4 of a triangle's size, docs/world.md) of a triangle
    // edge, where Bullet extends the neighbouring face: within 1e-6 m on a
    // terrain edge, unbounded (it may take the obstacle top) at a footprint edge.
    if (DistanceToObstacleEdge(*geometry, x, y) < 1e-4) {
      ++near_edges;
      continue;
    }
    if (DistanceToTerrainEdge(geometry->terrain, x, y) < 1e-4 && std::isfinite(expected)) {
      ++near_edges;
      EXPECT_NEAR(actual, expected, 1e-6) << x << ", " << y << ", " << z;
      continue;
    }
    ++compared;
    over_obstacles += surface > geometry->terrain.HeightAt(x, y) + 0.01;
    if (std::isinf(expected)) {
      EXPECT_TRUE(std::isinf(actual)) << x << ", " << y << ", " << z;
    } else {
      EXPECT_NEAR(actual, expected, 1e-9) << x << ", " << y << ", " << z;
    }
  }
  EXPECT_GT(compared, 19000);
  EXPECT_LT(near_edges, 1000);
  EXPECT_GT(over_obstacles, 200);  // the obstacle tops are exercised, not only the terrain
}

TEST(FlightTruthTest, GivenFlatGroundOffTheCorridorThenClearanceIsHeightAboveTheInfinitePlane) {
  world::WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 10.0);
  spec.y_range_m = Eigen::Vector2d(-3.0, 3.0);
  spec.ground_height_m = 0.25;
  const auto geometry = world::BuildWorldGeometry(spec, world::WorldKey(spec, 0, 0));
  const world::CollisionWorld collision(geometry);
  sim::FlightTruth truth(collision, Eigen::Vector3d(0.352, 0.352, 0.06));
  // Hand value: 2.0 - 0.25 above the plane, inside and far outside the corridor.
  EXPECT_NEAR(truth.Clearance(Eigen::Vector3d(1.0, 0.0, 2.0)), 1.75, 1e-12);
  EXPECT_NEAR(truth.Clearance(Eigen::Vector3d(50.0, -40.0, 2.0)), 1.75, 1e-12);
  EXPECT_NEAR(truth.Clearance(Eigen::Vector3d(50.0, -40.0, 2.0)), BulletClearance(collision, {50.0, -40.0, 2.0}), 1e-9);
  // Below the plane the downward ray finds nothing, as Bullet's does.
  EXPECT_EQ(truth.Clearance(Eigen::Vector3d(1.0, 0.0, 0.0)), BulletClearance(collision, {1.0, 0.0, 0.0}));
}

TEST(FlightTruthTest, GivenPosesNearTheSurfaceWhenTouchesIsAskedThenItAgreesWithBulletsContactTestEveryTime) {
  // Given a rough world with obstacles,
  const world::WorldSpec spec = RoughWorld();
  const auto geometry = world::BuildWorldGeometry(spec, world::WorldKey(spec, 0, 0));
  const world::CollisionWorld collision(geometry);
  const Eigen::Vector3d half_extents(0.352, 0.352, 0.06);
  sim::FlightTruth truth(collision, half_extents);
  RandomStream random(12, 0, "test.touches");
  // when the collision box flies low random walks (the bound window is reused
  // along them) and jumps to random poses 0.3 m below to 1 m above the surface,
  int touching = 0;
  Eigen::Vector3d position(0.0, 0.0, 0.0);
  for (int n = 0; n < 5000; ++n) {
    if (n % 400 == 0) {
      position.x() = random.Uniform(-3.0, 29.0);
      position.y() = random.Uniform(-5.0, 5.0);
    } else {
      position.x() += random.Uniform(-0.005, 0.02);
      position.y() += random.Uniform(-0.01, 0.01);
    }
    position.z() = geometry->SurfaceHeightAt(position.x(), position.y()) + random.Uniform(-0.3, 1.0);
    const Eigen::Matrix3d rotation = RandomAttitude(&random, 0.6);
    const bool expected = collision.Touches(position, rotation, half_extents);
    // then the answer is Bullet's every time,
    ASSERT_EQ(truth.Touches(position, rotation), expected) << n << ": " << position.transpose();
    touching += expected;
  }
  // and both answers and both paths (bound, Bullet) were exercised.
  EXPECT_GT(touching, 250);
  EXPECT_LT(touching, 4750);
  EXPECT_GT(truth.contact_tests_skipped(), 250);
  EXPECT_GT(truth.contact_tests(), 250);
}

TEST(FlightTruthTest, GivenRandomPosesWhenRotorHeightsAreAskedThenTheyAreRotorHeightsAboveSurfaceBitForBit) {
  // Given a rough world with obstacles and the paper's vehicle,
  const world::WorldSpec spec = RoughWorld();
  const auto geometry = world::BuildWorldGeometry(spec, world::WorldKey(spec, 0, 0));
  const world::CollisionWorld collision(geometry);
  const vehicle::VehicleModel model;
  sim::FlightTruth truth(collision, Eigen::Vector3d(0.352, 0.352, 0.06));
  RandomStream random(13, 0, "test.rotors");
  int over_obstacles = 0;
  vehicle::VehicleState state;
  for (int n = 0; n < 20000; ++n) {
    // when the vehicle wanders (short hops, and jumps across the corridor),
    if (n % 500 == 0) {
      state.position_m = Eigen::Vector3d(random.Uniform(-3.0, 29.0), random.Uniform(-5.0, 5.0), 0.0);
    } else {
      state.position_m += Eigen::Vector3d(random.Uniform(-0.01, 0.03), random.Uniform(-0.02, 0.02), 0.0);
    }
    state.position_m.z() =
        geometry->SurfaceHeightAt(state.position_m.x(), state.position_m.y()) + random.Uniform(0.0, 2.0);
    state.attitude = Eigen::Quaterniond(RandomAttitude(&random, 0.5));
    const std::array<double, 4> expected = vehicle::RotorHeightsAboveSurface(model, state, collision);
    const std::array<double, 4> actual = truth.RotorHeights(model, state);
    // then every rotor height is the same double, and so is the clearance's
    // surface over the heightfield (off it the clearance asks Bullet).
    for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(actual[i], expected[i]) << n << " rotor " << i;
    const double surface = geometry->SurfaceHeightAt(state.position_m.x(), state.position_m.y());
    const bool over_heightfield = std::abs(state.position_m.x() - 13.0) < 15.0 && std::abs(state.position_m.y()) < 4.0;
    if (over_heightfield) {
      ASSERT_EQ(truth.Clearance(state.position_m), state.position_m.z() - surface) << n;
    }
    over_obstacles += surface > geometry->terrain.HeightAt(state.position_m.x(), state.position_m.y()) + 0.01;
  }
  EXPECT_GT(over_obstacles, 200);  // obstacle tops exercised
}

}  // namespace
}  // namespace ridgeline::campaigns
