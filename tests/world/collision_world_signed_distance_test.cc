// CollisionWorld::SignedDistance: the distance when apart (as
// ClosestDistance), minus the penetration depth when the box is inside the
// ground or an obstacle, against hand-computed geometry.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "world/collision_world.h"

namespace ridgeline::world {
namespace {

const Eigen::Vector3d kVehicle(0.352, 0.352, 0.06);  // Table 1 collision half extents
const Eigen::Matrix3d kLevel = Eigen::Matrix3d::Identity();

WorldSpec Carton(double ground_m) {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 30.0);
  spec.y_range_m = Eigen::Vector2d(-4.0, 4.0);
  spec.ground_height_m = ground_m;
  BoxObstacle box;
  box.center_xy_m = {4.6, 0.0};
  box.size_m = {1.2, 0.8, 0.48};  // x 4.0 .. 5.2, y -0.4 .. 0.4, z ground .. ground + 0.48
  spec.boxes = {box};
  return spec;
}

TEST(CollisionWorldSignedDistanceTest, GivenTheBoxApartFromTheWorldThenItIsTheClosestDistance) {
  const CollisionWorld world(Carton(0.0));
  EXPECT_NEAR(world.SignedDistance({0.0, 0.0, 1.9}, kLevel, kVehicle, 3.0), 1.84, 1e-9);
  EXPECT_NEAR(world.SignedDistance({3.5, 0.0, 0.3}, kLevel, kVehicle, 3.0), 4.0 - 3.852, 1e-6);
  EXPECT_DOUBLE_EQ(world.SignedDistance({0.0, 0.0, 9.0}, kLevel, kVehicle, 1.0), 1.0);  // capped
}

TEST(CollisionWorldSignedDistanceTest, GivenTheBoxInsideTheFlatGroundThenItIsMinusTheDepthOfItsLowestCorner) {
  const CollisionWorld world(Carton(0.0));
  EXPECT_NEAR(world.SignedDistance({0.0, 0.0, 0.05}, kLevel, kVehicle, 1.0), -0.01, 1e-12);
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(world.SignedDistance({0.0, 0.0, 0.2}, roll, kVehicle, 1.0), 0.2 - 0.176 - 0.06 * std::cos(M_PI / 6.0),
              1e-12);
  EXPECT_EQ(world.ClosestDistance({0.0, 0.0, 0.05}, kLevel, kVehicle, 1.0), 0.0);
}

TEST(CollisionWorldSignedDistanceTest, GivenTheBoxSunkIntoTheCartonThenItIsMinusThePenetrationDepth) {
  // A heightfield ground (a slope far away makes it one) and the carton's
  // triangle mesh: GJK-EPA against a triangle converges to its own tolerance,
  // about 1e-6 m in double precision, so 1e-5 m bounds it with room.
  WorldSpec spec = Carton(0.0);
  spec.terrain.resolution_m = 0.1;
  spec.terrain.slopes.push_back({0.5, 0.0, Eigen::Vector2d(20.0, 0.0), Eigen::Vector2d(0.0, 1e9)});
  const CollisionWorld world(spec);
  // 2 cm into the carton's top.
  EXPECT_NEAR(world.SignedDistance({4.6, 0.0, 0.48 + 0.06 - 0.02}, kLevel, kVehicle, 1.0), -0.02, 1e-5);
  // 3 cm into its face at x = 4.0, low enough that the top is farther.
  EXPECT_NEAR(world.SignedDistance({4.0 - 0.352 + 0.03, 0.0, 0.25}, kLevel, kVehicle, 1.0), -0.03, 1e-5);
  // 1 cm into the heightfield ground, away from the carton.
  EXPECT_NEAR(world.SignedDistance({1.0, 0.0, 0.05}, kLevel, kVehicle, 1.0), -0.01, 1e-5);
}

}  // namespace
}  // namespace ridgeline::world
