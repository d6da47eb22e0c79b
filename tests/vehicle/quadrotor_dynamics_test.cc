#include "vehicle/quadrotor_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ridgeline::vehicle {
namespace {

VehicleState HoverState(const VehicleModel& model) {
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 2.0);
  state.motor_speed_rad_s.fill(model.HoverMotorSpeed());
  return state;
}

VehicleInputs HoldMotors(const VehicleState& state) {
  VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  return inputs;
}

TEST(QuadrotorDynamicsTest, HoverSpeedMatchesTable1) {
  const VehicleModel model;
  // sqrt(1.12 * 9.81 / (4 * 1.394e-7)) = 4438.9 rad/s (the paper's 4100 is below hover).
  EXPECT_NEAR(model.HoverMotorSpeed(), 4438.9, 0.1);
}

TEST(QuadrotorDynamicsTest, GivenHoverSpeedWhenFlyingTenSecondsThenHeightHoldsWithinOneMillimetre) {
  const VehicleModel model;
  VehicleState state = HoverState(model);
  const VehicleInputs inputs = HoldMotors(state);
  for (int k = 0; k < 10000; ++k) Step(model, inputs, &state);
  EXPECT_NEAR(state.time_s, 10.0, 1e-9);
  EXPECT_LT((state.position_m - Eigen::Vector3d(0.0, 0.0, 2.0)).norm(), 1e-3);
  EXPECT_LT(state.angular_velocity_rad_s.norm(), 1e-9);
}

TEST(QuadrotorDynamicsTest, GivenMotorsAtZeroWhenFallingThenPositionFollowsHalfGTSquared) {
  VehicleModel model;
  model.motor_speed_min_rad_s = 0.0;
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 100.0);
  VehicleInputs inputs;  // all commands zero, rotors start at rest
  for (int k = 0; k < 2000; ++k) Step(model, inputs, &state);
  // RK4 is exact for a constant acceleration.
  EXPECT_NEAR(state.position_m.z(), 100.0 - 0.5 * 9.81 * 4.0, 1e-9);
  EXPECT_NEAR(state.velocity_m_s.z(), -9.81 * 2.0, 1e-9);
}

TEST(QuadrotorDynamicsTest, GivenMotorStepWhenLaggingThenSpeedFollowsFirstOrderResponse) {
  const VehicleModel model;
  VehicleState state = HoverState(model);
  VehicleInputs inputs = HoldMotors(state);
  const double start = state.motor_speed_rad_s[0];
  const double target = start + 300.0;
  inputs.motor_speed_command_rad_s.fill(target);
  for (int k = 0; k < 153; ++k) Step(model, inputs, &state);  // one time constant
  EXPECT_NEAR(state.motor_speed_rad_s[0], target - 300.0 * std::exp(-1.0), 1e-6);
}

TEST(QuadrotorDynamicsTest, GivenCoarseStepsWhenMotorsSpinUpAndDownThenSpeedsAreTheExactExponentials) {
  // dt / Tm = 0.5: RK4 on the lag would miss exp(-0.5) by 2.4e-4 relative
  // (0.05 rad/s on a 200 rad/s step); the exact update holds to rounding.
  VehicleModel model;
  model.motor_time_constant_s = 0.02;
  model.motor_spin_down_time_constant_s = 0.01;
  VehicleState state = HoverState(model);
  state.motor_speed_rad_s = {4000.0, 4400.0, 4400.0, 4400.0};
  VehicleInputs inputs = HoldMotors(state);
  inputs.motor_speed_command_rad_s = {4200.0, 4200.0, 9000.0, 4400.0};  // up, down, clamped to 6500, held
  const QuadrotorDynamics dynamics(model, 0.01);
  for (int k = 0; k < 3; ++k) dynamics.Step(inputs, &state);
  EXPECT_NEAR(state.motor_speed_rad_s[0], 4200.0 - 200.0 * std::exp(-0.03 / 0.02), 1e-9);
  EXPECT_NEAR(state.motor_speed_rad_s[1], 4200.0 + 200.0 * std::exp(-0.03 / 0.01), 1e-9);
  EXPECT_NEAR(state.motor_speed_rad_s[2], 6500.0 - 2100.0 * std::exp(-0.03 / 0.02), 1e-9);
  EXPECT_EQ(state.motor_speed_rad_s[3], 4400.0);
}

TEST(QuadrotorDynamicsTest, GivenAMotorTransientWithDragWhenHalvingTheStepThenTheWholeStateErrorShrinksSixteenTimes) {
  // The rigid body's RK4 stages must see the rotor speeds of their own times
  // (t, t + dt/2, t + dt): rotor speeds held at a stage's start would leave a
  // first-order error (ratio 2), not RK4's fourth order (ratio 16).
  VehicleModel model;
  model.drag_linear_n_s_m = {0.1, 0.2, 0.3};
  model.drag_quadratic_n_s2_m2 = {0.03, 0.03, 0.06};
  model.rotor_drag_coefficient = 1e-4;
  model.motor_time_constant_s = 0.03;
  VehicleState start = HoverState(model);
  start.velocity_m_s = Eigen::Vector3d(2.0, -1.0, 0.5);
  start.angular_velocity_rad_s = Eigen::Vector3d(0.5, -0.3, 0.2);
  VehicleInputs inputs = HoldMotors(start);
  inputs.motor_speed_command_rad_s = {5200.0, 3600.0, 4900.0, 4100.0};  // a sharp wrench change
  inputs.wind_velocity_m_s = Eigen::Vector3d(-3.0, 1.0, 0.0);
  auto fly = [&](double dt) {
    VehicleState state = start;
    const QuadrotorDynamics dynamics(model, dt);
    const int steps = static_cast<int>(std::lround(0.2 / dt));
    for (int k = 0; k < steps; ++k) dynamics.Step(inputs, &state);
    Eigen::Matrix<double, 13, 1> flat;
    flat << state.position_m, state.velocity_m_s, state.attitude.coeffs(), state.angular_velocity_rad_s;
    return flat;
  };
  const Eigen::Matrix<double, 13, 1> reference = fly(1.0 / 64000.0);
  const double coarse = (fly(1.0 / 250.0) - reference).norm();
  const double fine = (fly(1.0 / 500.0) - reference).norm();
  EXPECT_GT(coarse, 1e-9);
  EXPECT_NEAR(coarse / fine, 16.0, 3.0);
}

TEST(QuadrotorDynamicsTest, RefusesATimeStepThatIsNotPositive) {
  const VehicleModel model;
  for (const double dt_s : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(static_cast<void>(QuadrotorDynamics(model, dt_s).time_step_s()), std::invalid_argument) << dt_s;
  }
}

/// Paper-form 12-state derivative [phi theta psi p q r u v w x y z] under the
/// rotor wrench [f_t, tau_x, tau_y, tau_z], evaluated through the nonlinear model.
Eigen::Matrix<double, 12, 1> PaperFormDerivative(const VehicleModel& model, const Eigen::Matrix<double, 12, 1>& x,
                                                 const Eigen::Vector4d& wrench) {
  VehicleState state;
  state.attitude = FromEulerAngles(x.segment<3>(0));
  state.angular_velocity_rad_s = x.segment<3>(3);
  const Eigen::Matrix3d rotation = state.attitude.toRotationMatrix();
  const Eigen::Vector3d body_velocity = x.segment<3>(6);
  state.velocity_m_s = rotation * body_velocity;
  state.position_m = x.segment<3>(9);
  const Eigen::Vector4d squared = AllocationMatrix(model).inverse() * wrench;
  for (int i = 0; i < 4; ++i) state.motor_speed_rad_s[i] = std::sqrt(squared[i]);
  VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  const VehicleStateDerivative d = ComputeDerivative(model, inputs, state);

  Eigen::Matrix<double, 12, 1> dx;
  // Euler rates from the quaternion rate by a central difference along q'.
  const double h = 1e-7;
  const Eigen::Vector4d q(state.attitude.w(), state.attitude.x(), state.attitude.y(), state.attitude.z());
  const Eigen::Vector4d plus = q + h * d.attitude_rate, minus = q - h * d.attitude_rate;
  dx.segment<3>(0) = (EulerAngles(Eigen::Quaterniond(plus[0], plus[1], plus[2], plus[3])) -
                      EulerAngles(Eigen::Quaterniond(minus[0], minus[1], minus[2], minus[3]))) /
                     (2 * h);
  dx.segment<3>(3) = d.angular_acceleration_rad_s2;
  dx.segment<3>(6) = rotation.transpose() * d.acceleration_m_s2 - state.angular_velocity_rad_s.cross(body_velocity);
  dx.segment<3>(9) = d.velocity_m_s;
  return dx;
}

TEST(QuadrotorDynamicsTest, GivenHoverWhenLinearisedNumericallyThenMatchesPaperAandB) {
  const VehicleModel model;
  const double g = model.gravity_m_s2;
  Eigen::Matrix<double, 12, 1> x0 = Eigen::Matrix<double, 12, 1>::Zero();
  x0[11] = 2.0;
  const Eigen::Vector4d w0(model.mass_kg * g, 0.0, 0.0, 0.0);

  Eigen::Matrix<double, 12, 12> a;
  Eigen::Matrix<double, 12, 4> b;
  for (int j = 0; j < 12; ++j) {
    const double h = 1e-6;
    Eigen::Matrix<double, 12, 1> plus = x0, minus = x0;
    plus[j] += h;
    minus[j] -= h;
    a.col(j) = (PaperFormDerivative(model, plus, w0) - PaperFormDerivative(model, minus, w0)) / (2 * h);
  }
  for (int j = 0; j < 4; ++j) {
    const double h = j == 0 ? 1e-4 : 1e-6;
    Eigen::Vector4d plus = w0, minus = w0;
    plus[j] += h;
    minus[j] -= h;
    b.col(j) = (PaperFormDerivative(model, x0, plus) - PaperFormDerivative(model, x0, minus)) / (2 * h);
  }

  // Paper eqs. 17-23 in ENU/FLU: phi'=p, theta'=q, psi'=r, u'=+g theta,
  // v'=-g phi, w'=f_t/m, x'=u, y'=v, z'=w (the paper's u'=-g theta, v'=g phi,
  // w'=-f_t/m carry its frame's signs).
  Eigen::Matrix<double, 12, 12> expected_a = Eigen::Matrix<double, 12, 12>::Zero();
  expected_a(0, 3) = expected_a(1, 4) = expected_a(2, 5) = 1.0;
  expected_a(6, 1) = g;
  expected_a(7, 0) = -g;
  expected_a(9, 6) = expected_a(10, 7) = expected_a(11, 8) = 1.0;
  Eigen::Matrix<double, 12, 4> expected_b = Eigen::Matrix<double, 12, 4>::Zero();
  expected_b(8, 0) = 1.0 / model.mass_kg;
  expected_b(3, 1) = 1.0 / model.inertia_xx_kg_m2;
  expected_b(4, 2) = 1.0 / model.inertia_yy_kg_m2;
  expected_b(5, 3) = 1.0 / model.inertia_zz_kg_m2;

  EXPECT_LT((a - expected_a).cwiseAbs().maxCoeff(), 1e-5) << "A =\n" << a;
  EXPECT_LT((b - expected_b).cwiseAbs().maxCoeff(), 1e-4) << "B =\n" << b;
}

TEST(QuadrotorDynamicsTest, AllocationProducesThePositiveRollPitchYawTorquesOfTheLayout) {
  const VehicleModel model;
  const double hover = model.HoverMotorSpeed();
  // Left rotors (2 rear-left, 3 front-left) faster: positive roll torque about +x (forward).
  const Eigen::Vector4d roll = RotorWrench(model, {hover, hover + 10, hover + 10, hover});
  EXPECT_GT(roll[1], 0.0);
  EXPECT_NEAR(roll[2], 0.0, 1e-12);
  // Rear rotors (2, 4) faster: nose pitches down, positive torque about +y (left).
  const Eigen::Vector4d pitch = RotorWrench(model, {hover, hover + 10, hover, hover + 10});
  EXPECT_GT(pitch[2], 0.0);
  EXPECT_NEAR(pitch[1], 0.0, 1e-12);
  // Clockwise rotors (3, 4) faster: reaction torque counter-clockwise, +z.
  const Eigen::Vector4d yaw = RotorWrench(model, {hover, hover, hover + 10, hover + 10});
  EXPECT_GT(yaw[3], 0.0);
}

TEST(QuadrotorDynamicsTest, GivenTorqueFreeTumbleWhenHalvingTheStepThenErrorShrinksAboutSixteenTimes) {
  VehicleModel model;
  model.gravity_m_s2 = 0.0;
  model.motor_speed_min_rad_s = 0.0;
  VehicleState start;
  start.angular_velocity_rad_s = Eigen::Vector3d(3.0, 0.2, 1.5);  // near the unstable middle axis
  const VehicleInputs inputs;
  auto fly = [&](double dt) {
    VehicleState state = start;
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    for (int k = 0; k < steps; ++k) StepWithTimeStep(model, inputs, dt, &state);
    return state;
  };
  const VehicleState reference = fly(1.0 / 16000.0);
  const double coarse = (fly(1.0 / 500.0).angular_velocity_rad_s - reference.angular_velocity_rad_s).norm();
  const double fine = (fly(1.0 / 1000.0).angular_velocity_rad_s - reference.angular_velocity_rad_s).norm();
  EXPECT_NEAR(coarse / fine, 16.0, 3.0);

  // Energy and angular momentum (world frame) are conserved to the RK4 error.
  const VehicleState end = fly(1.0 / 1000.0);
  const Eigen::Vector3d inertia(model.inertia_xx_kg_m2, model.inertia_yy_kg_m2, model.inertia_zz_kg_m2);
  auto energy = [&](const VehicleState& s) {
    return 0.5 * s.angular_velocity_rad_s.dot(inertia.cwiseProduct(s.angular_velocity_rad_s));
  };
  auto momentum = [&](const VehicleState& s) {
    return Eigen::Vector3d(s.attitude * inertia.cwiseProduct(s.angular_velocity_rad_s));
  };
  EXPECT_NEAR(energy(end) / energy(start), 1.0, 1e-7);
  EXPECT_LT((momentum(end) - momentum(start)).norm() / momentum(start).norm(), 1e-7);
}

TEST(QuadrotorDynamicsTest,
     GivenTiltedDraggedStateInGroundEffectWhenComputingAccelerationThenItEqualsTheDerivativesBitForBit) {
  // Given: every term of the translational equation switched on (drag, rotor
  // drag, wind, an external force, ground effect per rotor, a failed motor),
  // a tilted, unnormalised attitude and unequal rotor speeds.
  VehicleModel model;
  model.drag_linear_n_s_m = {0.1, 0.2, 0.3};
  model.drag_quadratic_n_s2_m2 = {0.03, 0.03, 0.06};
  model.rotor_drag_coefficient = 1e-4;
  model.failed_motor = 3;
  model.failed_motor_thrust_scale = 0.4;
  VehicleState state = HoverState(model);
  state.time_s = 1.0;
  state.velocity_m_s = Eigen::Vector3d(1.8, -0.4, 0.3);
  state.attitude = Eigen::Quaterniond(0.97, 0.1, -0.2, 0.05);  // |q| != 1, as in an RK4 stage
  state.angular_velocity_rad_s = Eigen::Vector3d(0.3, -0.1, 0.2);
  state.motor_speed_rad_s = {400.0, 420.0, 380.0, 450.0};
  VehicleInputs inputs = HoldMotors(state);
  inputs.wind_velocity_m_s = Eigen::Vector3d(-2.0, 1.0, 0.5);
  inputs.external_force_n = Eigen::Vector3d(0.1, 0.0, -0.2);
  inputs.rotor_height_above_surface_m = {0.2, 0.5, 1.0, 3.0};
  // When / then: the IMU's shortcut gives the full derivative's v' exactly
  // (a dropped term would show: each moves v' well above rounding), far from
  // hover's zero.
  const Eigen::Vector3d full = ComputeDerivative(model, inputs, state).acceleration_m_s2;
  const Eigen::Vector3d shortcut = ComputeAcceleration(model, inputs, state);
  for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(shortcut[axis], full[axis]) << "axis " << axis;
  EXPECT_GT(full.norm(), 0.5);
}

TEST(VehicleModelTest, RefusesOutOfRangeParametersByName) {
  VehicleModel model;
  model.mass_kg = -1.0;
  model.motor_speed_max_rad_s = 4000.0;  // below hover for the default mass
  const FieldErrors errors = model.Validate();
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors[0].path, "mass_kg");
  EXPECT_NE(errors[0].message.find("found -1"), std::string::npos);

  VehicleModel weak;
  weak.motor_speed_max_rad_s = 4000.0;
  const FieldErrors weak_errors = weak.Validate();
  ASSERT_EQ(weak_errors.size(), 1u);
  EXPECT_EQ(weak_errors[0].path, "motor_speed_max_rad_s");
}

}  // namespace
}  // namespace ridgeline::vehicle
