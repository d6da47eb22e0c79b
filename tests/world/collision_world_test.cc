#include "world/collision_world.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ridgeline::world {
namespace {

WorldSpec CartonWorld() {
  WorldSpec spec;
  spec.boxes.push_back({Eigen::Vector2d(4.6, 0.0), Eigen::Vector3d(1.2, 0.8, 0.48)});
  return spec;
}

TEST(CollisionWorldTest, GivenFlatGroundWhenRayPointsDownThenRangeIsHeight) {
  const CollisionWorld world(CartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(0.3, -1.2, 1.9);
  const RayHit hit = world.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.9, 1e-9);
}

TEST(CollisionWorldTest, GivenTiltedRayWhenOverFlatGroundThenRangeIsHeightOverCosine) {
  const CollisionWorld world(CartonWorld());
  const double tilt = 0.6;
  Ray ray;
  ray.origin_m = Eigen::Vector3d(0.0, 0.0, 2.0);
  ray.direction = Eigen::Vector3d(std::sin(tilt), 0.0, -std::cos(tilt));
  const RayHit hit = world.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 2.0 / std::cos(tilt), 1e-9);
}

TEST(CollisionWorldTest, GivenBoxWhenRayPointsDownOnItThenRangeEndsOnTheTop) {
  const CollisionWorld world(CartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(4.9, 0.1, 1.9);
  const RayHit hit = world.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.9 - 0.48, 1e-9);
  EXPECT_DOUBLE_EQ(world.SurfaceHeightAt(4.9, 0.1), 0.48);
  EXPECT_DOUBLE_EQ(world.SurfaceHeightAt(3.9, 0.1), 0.0);
}

TEST(CollisionWorldTest, GivenRangeShorterThanHeightThenNoHit) {
  const CollisionWorld world(CartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(0.0, 0.0, 5.0);
  ray.max_range_m = 4.0;
  EXPECT_FALSE(world.CastRay(ray).hit);
}

TEST(CollisionWorldTest, TouchesDetectsContactWithBoxAndGroundOnly) {
  const CollisionWorld world(CartonWorld());
  const Eigen::Vector3d half(0.35, 0.35, 0.06);
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  EXPECT_FALSE(world.Touches(Eigen::Vector3d(0.0, 0.0, 1.0), level, half));
  EXPECT_TRUE(world.Touches(Eigen::Vector3d(0.0, 0.0, 0.05), level, half));  // in the ground
  EXPECT_TRUE(world.Touches(Eigen::Vector3d(4.6, 0.0, 0.5), level, half));   // on the box top
  EXPECT_FALSE(world.Touches(Eigen::Vector3d(4.6, 0.0, 0.6), level, half));  // 6 cm above it
  EXPECT_TRUE(world.Touches(Eigen::Vector3d(3.7, 0.0, 0.3), level, half));   // arm into the side
}

}  // namespace
}  // namespace ridgeline::world
