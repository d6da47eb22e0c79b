#include "world/occupancy_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/random_stream.h"
#include "test_support/ray_sweep.h"
#include "world/collision_world.h"

namespace ridgeline::world {
namespace {

/// Compares the map with Bullet over `rays` random rays (MakeSweepRays: down
/// and tilted up to 45 degrees, a third aimed at obstacle edges).
SweepSummary Sweep(const WorldSpec& spec, std::size_t rays, std::uint64_t seed, bool with_stock = false) {
  const auto geometry = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  const CollisionWorld exact(geometry);
  const OccupancyMap map(geometry);
  return CompareRays(exact, map, MakeSweepRays(*geometry, rays, seed), with_stock);
}

WorldSpec GridAlignedCartonWorld() {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 12.0);
  spec.y_range_m = Eigen::Vector2d(-3.0, 3.0);
  spec.boxes.push_back({Eigen::Vector2d(4.6, 0.0), Eigen::Vector3d(1.2, 0.8, 0.48)});
  return spec;
}

TEST(OccupancyMapTest, GivenCartonWorldWhenSweepingRaysThenNoneLeaksAndAlmostAllAreWithinOneVoxel) {
  const WorldSpec spec = GridAlignedCartonWorld();
  const SweepSummary result = Sweep(spec, 20000, 1);
  EXPECT_GT(result.exact_hits, 19000u);
  EXPECT_EQ(result.ours.leaks, 0u);
  EXPECT_LT(result.grazing, 10u);
  // The 0.48 m top is voxelised up to 0.50 m, but hits are refined against
  // the exact box, so rays grazing the top edge still read the ground beyond.
  EXPECT_EQ(result.ours.over_one_voxel, 0u);
  EXPECT_LT(result.ours.p99_m, 1e-9);
  EXPECT_LT(result.ours.max_m, 1e-3);
}

TEST(OccupancyMapTest, GivenOffGridBoxWhenSweepingRaysThenNoneLeaks) {
  WorldSpec spec = GridAlignedCartonWorld();
  spec.boxes[0].center_xy_m = Eigen::Vector2d(4.613, 0.021);
  spec.boxes[0].size_m = Eigen::Vector3d(1.187, 0.793, 0.4711);
  spec.ground_height_m = 0.0123;
  const SweepSummary result = Sweep(spec, 20000, 2, /*with_stock=*/true);
  EXPECT_EQ(result.ours.leaks, 0u);
  EXPECT_EQ(result.ours.over_one_voxel, 0u);
  EXPECT_EQ(result.stock.leaks, 0u);
}

/// Steep generated terrain: fBm with 1.5 m relief over 6 m wavelengths,
/// ridges, a 0.6 m cliff, a trench, plus random boxes, walls and poles.
WorldSpec SteepWorld() {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 38.0);
  spec.y_range_m = Eigen::Vector2d(-5.0, 5.0);
  spec.seed = 5;
  spec.terrain.resolution_m = 0.1;
  spec.terrain.fbm.push_back({1.5, 6.0, 5, 0.5, 2.0});
  spec.terrain.ridged.push_back({0.3, 3.0, 3, 0.5, 2.0});
  spec.terrain.steps.push_back({15.0, 0.6, 0.0, 0.0});
  spec.terrain.ditches.push_back({Eigen::Vector2d(25.0, 0.0), 80.0, 0.4, 0.4, 0.05});
  for (const ObstacleKind kind : {ObstacleKind::kBox, ObstacleKind::kWall, ObstacleKind::kCylinder}) {
    RandomObstacles set;
    set.kind = kind;
    set.per_100m = 20.0;
    set.max_yaw_deg = 30.0;
    if (set.kind == ObstacleKind::kWall)
      set.size_min_m = Eigen::Vector3d(0.1, 1.0, 0.5), set.size_max_m = Eigen::Vector3d(0.3, 3.0, 1.5);
    if (set.kind == ObstacleKind::kCylinder)
      set.size_min_m = Eigen::Vector3d(0.05, 0.0, 0.5), set.size_max_m = Eigen::Vector3d(0.3, 0.0, 3.0);
    spec.random_obstacles.push_back(set);
  }
  return spec;
}

TEST(OccupancyMapTest, GivenSteepTerrainAndObstaclesWhenSweepingThenEveryRayIsWithinOneVoxelAndNoneLeaks) {
  const SweepSummary result = Sweep(SteepWorld(), 30000, 3, /*with_stock=*/true);
  EXPECT_GT(result.exact_hits, 29000u);
  EXPECT_EQ(result.ours.leaks, 0u);
  EXPECT_EQ(result.ours.over_one_voxel, 0u);
  // Ours is exact: the typical ray agrees with Bullet to rounding. Bullet's
  // own triangle edge tolerance (hits accepted ~1e-4 of a triangle's size
  // outside its edges) puts a few of its answers off the exact planes, by up
  // to a fraction of a millimetre for grazing rays.
  EXPECT_LT(result.ours.p99_m, 1e-9);
  EXPECT_LT(result.ours.max_m, 1e-3);
  EXPECT_LT(result.grazing, 10u);
  // The stock single-precision OcTree::castRay over the same voxels reads
  // early almost always; it is the comparison, not the rangefinder.
  EXPECT_LT(result.stock.leaks, 10u);
}

TEST(OccupancyMapTest, GivenFlightLoopRaysThenOursMatchesBulletExactly) {
  const WorldSpec spec = SteepWorld();
  const auto geometry = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  const SweepSummary result =
      CompareRays(CollisionWorld(geometry), OccupancyMap(geometry), MakeFlightLoopRays(*geometry, 20000, 4), false);
  EXPECT_EQ(result.exact_hits, 20000u);
  EXPECT_EQ(result.ours.over_one_voxel, 0u);
  EXPECT_LT(result.ours.p99_m, 1e-9);
  EXPECT_LT(result.ours.max_m, 1e-3);
}

TEST(OccupancyMapTest, GivenFlatGroundWhenRayPointsDownThenRangeIsExact) {
  const OccupancyMap map(GridAlignedCartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(1.01, 0.37, 1.9);
  const RayHit hit = map.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.9, 1e-6);
}

TEST(OccupancyMapTest, GivenBoxTopOffTheGridThenRangeEndsOnTheExactTopNotTheVoxelTop) {
  const OccupancyMap map(GridAlignedCartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(4.6, 0.0, 1.9);
  const RayHit hit = map.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  // 0.48 m box: its top voxel spans [0.45, 0.50]; the refined hit is on the
  // box top itself, 1.42 m down.
  EXPECT_NEAR(hit.range_m, 1.42, 1e-9);
}

TEST(OccupancyMapTest, GivenRayPointingUpThenNoHit) {
  const OccupancyMap map(GridAlignedCartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  ray.direction = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(map.CastRay(ray).hit);
}

TEST(OccupancyMapTest, GivenARegionBuildBeyondOctomapsKeyRangeThenRaysWorkAndTheOcTreeIsRefused) {
  // A 2 km long region at 5 cm voxels reaches 40,000 voxels from the origin:
  // no OcTree can hold it, but the map's own query needs none.
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-100.0, 2100.0);
  spec.y_range_m = Eigen::Vector2d(-5.0, 5.0);
  spec.build = WorldBuild::kMissionReach;
  spec.terrain.resolution_m = 0.5;
  spec.terrain.slopes.push_back({0.1, 0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d(-1e9, 1e9)});
  ASSERT_TRUE(spec.Validate().empty());
  const BuildRegion region{{1900.0, -2.0}, {2050.0, 2.0}};
  const OccupancyMap map(BuildWorldGeometry(spec, WorldKey(spec, 0, 0), &region));
  Ray ray;
  ray.origin_m = Eigen::Vector3d(2000.0, 0.0, 205.0);
  const RayHit hit = map.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 5.0, 1e-9);  // ground z = 0.1 x = 200 m
  try {
    map.tree();
    ADD_FAILURE() << "built";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("beyond the OctoMap's key range"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace ridgeline::world
