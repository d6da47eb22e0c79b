#include <gtest/gtest.h>

#include <cmath>

#include "test_support/rotor_terrain.h"
#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::vehicle {
namespace {

VehicleState HoverAt(const VehicleModel& model, double height_m) {
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, height_m);
  state.motor_speed_rad_s.fill(model.HoverMotorSpeed());
  return state;
}

VehicleInputs Hold(const VehicleState& state) {
  VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  return inputs;
}

// The paper's vertical channel (eqs. 24-29): thrust = m g + K u through the
// motor lag, G_v(s) = (K/m) / (s (Tm s + 1)), with K = 1542, Tm = 0.153 s and
// m = 1.2 kg (Table 4). Its step response is v(t) = (K u / m)(t - Tm (1 - e^{-t/Tm})).
TEST(VerticalChannelTest, GivenSmallThrustStepThenVerticalVelocityFollowsThePapersGv) {
  VehicleModel model;
  model.mass_kg = 1.2;
  model.motor_time_constant_s = 0.153;
  const double gain = 1542.0;
  const double u = 0.05 / gain;  // a 0.05 N step, 0.4 % of the weight
  VehicleState state = HoverAt(model, 10.0);
  VehicleInputs inputs;
  const double thrust = model.mass_kg * model.gravity_m_s2 + gain * u;
  inputs.motor_speed_command_rad_s.fill(std::sqrt(thrust / (4.0 * model.thrust_coefficient)));
  const double tm = model.motor_time_constant_s;
  double worst = 0.0;
  const double final_velocity = gain * u / model.mass_kg * (2.0 - tm * (1.0 - std::exp(-2.0 / tm)));
  for (int k = 1; k <= 2000; ++k) {
    Step(model, inputs, &state);
    const double t = state.time_s;
    const double expected = gain * u / model.mass_kg * (t - tm * (1.0 - std::exp(-t / tm)));
    worst = std::max(worst, std::abs(state.velocity_m_s.z() - expected));
  }
  // The rotor-speed lag makes the thrust lag first order only to first order
  // in the step: relative error about step / (2 thrust) = 0.2 %; allow 1 %.
  EXPECT_LT(worst, 0.01 * final_velocity);
  EXPECT_GT(final_velocity, 0.07);  // the response is not trivially small (0.078 m/s)
}

TEST(MotorTest, GivenSeparateSpinDownConstantThenSlowingFollowsItAndSpeedingUpTheOther) {
  VehicleModel model;
  model.motor_time_constant_s = 0.0125;
  model.motor_spin_down_time_constant_s = 0.025;
  VehicleState state = HoverAt(model, 10.0);
  const double start = state.motor_speed_rad_s[0];
  VehicleInputs inputs = Hold(state);
  inputs.motor_speed_command_rad_s = {start - 400.0, start + 400.0, start - 400.0, start + 400.0};
  for (int k = 0; k < 25; ++k) StepWithTimeStep(model, inputs, 0.001, &state);  // 25 ms
  EXPECT_NEAR(state.motor_speed_rad_s[0], start - 400.0 * (1.0 - std::exp(-1.0)), 0.01);
  EXPECT_NEAR(state.motor_speed_rad_s[1], start + 400.0 * (1.0 - std::exp(-2.0)), 0.01);
}

TEST(MotorTest, GivenMotorOneFailsAtHalfThrustThenWrenchLosesItsShareAndRollsAndPitches) {
  VehicleModel model;
  model.failed_motor = 1;
  model.failed_motor_thrust_scale = 0.5;
  model.motor_failure_time_s = 1.0;
  VehicleState state = HoverAt(model, 10.0);
  const VehicleInputs inputs = Hold(state);
  const double weight = model.mass_kg * model.gravity_m_s2;
  state.time_s = 0.5;
  EXPECT_NEAR(RotorWrenchWithEffects(model, inputs, state)[0], weight, 1e-9);
  state.time_s = 1.0;
  const Eigen::Vector4d wrench = RotorWrenchWithEffects(model, inputs, state);
  EXPECT_NEAR(wrench[0], 0.875 * weight, 1e-9);
  const double a = model.arm_length_m * std::sqrt(0.5);
  // Motor 1 front-right lost weight/8: roll +a w/8 (right side drops: positive roll), pitch +a w/8 (nose down).
  EXPECT_NEAR(wrench[1], a * weight / 8.0, 1e-9);
  EXPECT_NEAR(wrench[2], a * weight / 8.0, 1e-9);
  const double speed_squared = model.HoverMotorSpeed() * model.HoverMotorSpeed();
  EXPECT_NEAR(wrench[3], 0.5 * model.drag_torque_coefficient * speed_squared, 1e-12);
}

TEST(GroundEffectTest, GivenCheesemanBennettFormThenFactorMatchesHandValuesAndIsClamped) {
  const VehicleModel model;  // R = 0.127 m
  EXPECT_NEAR(GroundEffectFactor(model, 0.127), 1.0 / (1.0 - 1.0 / 16.0), 1e-12);
  EXPECT_NEAR(GroundEffectFactor(model, 0.254), 1.0 / (1.0 - 1.0 / 64.0), 1e-12);
  EXPECT_NEAR(GroundEffectFactor(model, 0.01), 1.0 / (1.0 - 0.25), 1e-12);  // clamped at z / R = 0.5
  EXPECT_DOUBLE_EQ(GroundEffectFactor(model, VehicleInputs::kFarFromSurface), 1.0);
  VehicleModel off = model;
  off.ground_effect = false;
  EXPECT_EQ(GroundEffectFactor(off, 0.127), 1.0);
}

TEST(GroundEffectTest, GivenHoverSpeedOneRotorRadiusAboveGroundThenVehicleAcceleratesUp) {
  const VehicleModel model;
  const VehicleState state = HoverAt(model, 0.127);
  VehicleInputs inputs = Hold(state);
  inputs.rotor_height_above_surface_m.fill(0.127);
  const VehicleStateDerivative derivative = ComputeDerivative(model, inputs, state);
  EXPECT_NEAR(derivative.acceleration_m_s2.z(), model.gravity_m_s2 * (16.0 / 15.0 - 1.0), 1e-9);
}

TEST(DragTest, GivenQuadraticDragWhenFallingThenTerminalVelocityIsRootOfWeightOverD2) {
  VehicleModel model;
  model.motor_speed_min_rad_s = 0.0;
  model.drag_quadratic_n_s2_m2 = {0.03, 0.03, 0.06};
  VehicleState state;
  state.position_m.z() = 1000.0;
  const VehicleInputs inputs;
  for (int k = 0; k < 20000; ++k) Step(model, inputs, &state);  // 20 s, terminal after ~5 s
  EXPECT_NEAR(state.velocity_m_s.z(), -std::sqrt(model.mass_kg * model.gravity_m_s2 / 0.06), 1e-6);
}

TEST(DragTest, GivenWindOnHoveringVehicleThenDragPushesItDownwindByLinearAndQuadraticTerms) {
  VehicleModel model;
  model.drag_linear_n_s_m = {0.2, 0.2, 0.2};
  model.drag_quadratic_n_s2_m2 = {0.03, 0.03, 0.06};
  model.rotor_drag_coefficient = 1e-6;
  const VehicleState state = HoverAt(model, 10.0);
  VehicleInputs inputs = Hold(state);
  inputs.wind_velocity_m_s = Eigen::Vector3d(0.0, 5.0, 0.0);  // blowing toward +y
  const VehicleStateDerivative derivative = ComputeDerivative(model, inputs, state);
  const double rotor = 1e-6 * 4.0 * model.HoverMotorSpeed() * 5.0;
  EXPECT_NEAR(derivative.acceleration_m_s2.y(), (0.2 * 5.0 + 0.03 * 25.0 + rotor) / model.mass_kg, 1e-9);
  EXPECT_NEAR(derivative.acceleration_m_s2.x(), 0.0, 1e-12);
}

TEST(VehicleModelTest, RefusesOutOfRangeAerodynamicParametersByPath) {
  VehicleModel model;
  model.failed_motor = 5;
  model.failed_motor_thrust_scale = 1.5;
  model.drag_quadratic_n_s2_m2 = {0.0, -1.0, 0.0};
  model.motor_spin_down_time_constant_s = -0.1;
  const FieldErrors errors = model.Validate();
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].path, "motor_spin_down_time_constant_s");
  EXPECT_EQ(errors[1].path, "failed_motor");
  EXPECT_EQ(errors[2].path, "failed_motor_thrust_scale");
  EXPECT_EQ(errors[3].path, "drag_quadratic_n_s2_m2/1");
}

}  // namespace
}  // namespace ridgeline::vehicle

namespace ridgeline::vehicle {
namespace {

TEST(GroundEffectTest, GivenBoxUnderTheFrontRotorsThenOnlyTheyAreLowAndGetMoreThrust) {
  world::WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-5.0, 5.0);
  spec.y_range_m = Eigen::Vector2d(-5.0, 5.0);
  // A 0.48 m carton whose rear edge lies between the front and rear rotors (x = +-0.159 m).
  world::BoxObstacle box;
  box.center_xy_m = Eigen::Vector2d(0.6, 0.0);
  box.size_m = Eigen::Vector3d(1.2, 1.0, 0.48);
  spec.boxes.push_back(box);
  const world::CollisionWorld world(spec);
  const VehicleModel model;
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 0.68);
  state.motor_speed_rad_s.fill(model.HoverMotorSpeed());
  const std::array<double, 4> heights = RotorHeightsAboveSurface(model, state, world);
  // Motors 1 and 3 are at the front (+x), 2 and 4 at the rear.
  EXPECT_NEAR(heights[0], 0.20, 1e-12);
  EXPECT_NEAR(heights[2], 0.20, 1e-12);
  EXPECT_NEAR(heights[1], 0.68, 1e-12);
  EXPECT_NEAR(heights[3], 0.68, 1e-12);
  VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  inputs.rotor_height_above_surface_m = heights;
  const Eigen::Vector4d wrench = RotorWrenchWithEffects(model, inputs, state);
  const double quarter = model.mass_kg * model.gravity_m_s2 / 4.0;
  const double front = quarter * GroundEffectFactor(model, 0.20);
  const double rear = quarter * GroundEffectFactor(model, 0.68);
  EXPECT_NEAR(wrench[0], 2.0 * front + 2.0 * rear, 1e-9);
  // Extra front thrust pitches the nose up: negative pitch torque about body y.
  EXPECT_NEAR(wrench[2], -2.0 * model.arm_length_m * std::sqrt(0.5) * (front - rear), 1e-9);
  EXPECT_LT(wrench[2], -0.01);
}

}  // namespace
}  // namespace ridgeline::vehicle
