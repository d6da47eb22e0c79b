#include "gnc/control_allocator.h"

#include <gtest/gtest.h>

#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::gnc {
namespace {

Eigen::Vector4d Wrench(const vehicle::VehicleModel& model, const AllocationResult& result) {
  return vehicle::RotorWrench(model, result.motor_speed_command_rad_s);
}

TEST(ControlAllocatorTest, GivenFeasibleWrenchThenEveryPriorityDeliversItExactly) {
  const vehicle::VehicleModel model;
  const Eigen::Vector3d torque(0.02, -0.01, 0.002);
  for (const auto priority : {SaturationPriority::kClip, SaturationPriority::kThrust, SaturationPriority::kAttitude}) {
    const AllocationResult result = ControlAllocator(model, priority).Allocate(12.0, torque);
    EXPECT_FALSE(result.saturated);
    const Eigen::Vector4d w = Wrench(model, result);
    EXPECT_NEAR(w[0], 12.0, 1e-9);
    EXPECT_NEAR((w.tail<3>() - torque).norm(), 0.0, 1e-12);
  }
}

TEST(ControlAllocatorTest, GivenHighThrustAndRollWhenThrustPriorityThenThrustKeptAndTorqueScaled) {
  const vehicle::VehicleModel model;
  const double max_thrust = 4.0 * model.thrust_coefficient * model.motor_speed_max_rad_s * model.motor_speed_max_rad_s;
  const double thrust = 0.95 * max_thrust;
  const Eigen::Vector3d torque(0.5, 0.0, 0.0);  // far more roll than the 5% headroom allows
  const AllocationResult result = ControlAllocator(model, SaturationPriority::kThrust).Allocate(thrust, torque);
  EXPECT_TRUE(result.saturated);
  const Eigen::Vector4d w = Wrench(model, result);
  EXPECT_NEAR(w[0], thrust, 1e-9 * thrust);
  EXPECT_GT(result.torque_scale, 0.0);
  EXPECT_LT(result.torque_scale, 1.0);
  // Torque direction kept, magnitude scaled.
  EXPECT_NEAR(w[1], result.torque_scale * 0.5, 1e-9);
  EXPECT_NEAR(w[2], 0.0, 1e-9);
}

TEST(ControlAllocatorTest, GivenHighThrustAndRollWhenAttitudePriorityThenTorqueKeptAndThrustGives) {
  const vehicle::VehicleModel model;
  const double max_thrust = 4.0 * model.thrust_coefficient * model.motor_speed_max_rad_s * model.motor_speed_max_rad_s;
  const Eigen::Vector3d torque(0.5, 0.0, 0.0);
  const AllocationResult result =
      ControlAllocator(model, SaturationPriority::kAttitude).Allocate(0.95 * max_thrust, torque);
  const Eigen::Vector4d w = Wrench(model, result);
  EXPECT_NEAR((w.tail<3>() - torque).norm(), 0.0, 1e-9);
  EXPECT_LT(w[0], 0.95 * max_thrust);
  // Clip delivers neither.
  const Eigen::Vector4d clipped = Wrench(model, ControlAllocator(model).Allocate(0.95 * max_thrust, torque));
  EXPECT_LT(clipped[1], 0.5 - 1e-3);
}

}  // namespace
}  // namespace ridgeline::gnc
