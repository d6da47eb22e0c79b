#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "world/collision_world.h"

namespace ridgeline::world {
namespace {

WorldSpec OneBox() {
  WorldSpec spec;
  spec.ground_height_m = 0.0;
  BoxObstacle box;
  box.center_xy_m = {4.6, 0.0};
  box.size_m = {1.2, 0.8, 0.48};  // the paper's carton: x 4.0 .. 5.2, y -0.4 .. 0.4, z 0 .. 0.48
  spec.boxes = {box};
  return spec;
}

const Eigen::Vector3d kVehicle(0.352, 0.352, 0.06);  // Table 1 collision half extents

TEST(CollisionWorldClosestDistanceTest, GivenLevelVehicleOverGroundThenDistanceIsHeightOfItsBottom) {
  const CollisionWorld world(OneBox());
  EXPECT_NEAR(world.ClosestDistance({0.0, 0.0, 1.9}, Eigen::Matrix3d::Identity(), kVehicle), 1.84, 1e-9);
  // Rolled 30 degrees: the lowest corner is 0.352 sin 30 + 0.06 cos 30 below the centre.
  const Eigen::Matrix3d roll = Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(world.ClosestDistance({0.0, 0.0, 1.9}, roll, kVehicle), 1.9 - 0.176 - 0.06 * std::cos(M_PI / 6.0), 1e-9);
}

TEST(CollisionWorldClosestDistanceTest, GivenVehicleOverOrBesideTheBoxThenGjkDistanceIsExact) {
  const CollisionWorld world(OneBox());
  // Over the box: bottom at 1.9 - 0.06, box top at 0.48.
  EXPECT_NEAR(world.ClosestDistance({4.6, 0.0, 1.9}, Eigen::Matrix3d::Identity(), kVehicle), 1.9 - 0.06 - 0.48, 1e-6);
  // Beside the box, low: nearest is the box's face at x = 4.0; vehicle front at 3.5 + 0.352.
  EXPECT_NEAR(world.ClosestDistance({3.5, 0.0, 0.3}, Eigen::Matrix3d::Identity(), kVehicle), 4.0 - 3.852, 1e-6);
  // Diagonal from the box's top edge: corner-to-edge distance hypot(dx, dz).
  const double dx = 4.0 - (3.0 + 0.352);
  const double dz = (1.0 - 0.06) - 0.48;
  EXPECT_NEAR(world.ClosestDistance({3.0, 0.0, 1.0}, Eigen::Matrix3d::Identity(), kVehicle),
              std::min(std::hypot(dx, dz), 1.0 - 0.06), 1e-6);
  // Penetrating: 0.
  EXPECT_EQ(world.ClosestDistance({4.6, 0.0, 0.5}, Eigen::Matrix3d::Identity(), kVehicle), 0.0);
}

}  // namespace
}  // namespace ridgeline::world
