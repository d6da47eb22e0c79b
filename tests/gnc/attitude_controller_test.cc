#include "gnc/attitude_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace ridgeline::gnc {
namespace {

// Distinct gains per axis, so a swapped axis shows as a wrong magnitude.
AttitudeControllerConfig DistinctGains() {
  AttitudeControllerConfig config;
  config.angle_gain_1_s = {4.0, 6.0, 2.0};
  config.rate_gain_n_m_s = {0.3, 0.5, 0.2};
  config.rate_damping_n_m_s2 = {0.1, 0.07, 0.02};
  config.max_rate_rad_s = 3.0;
  return config;
}

Eigen::Quaterniond About(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis));
}

bool HasPath(const FieldErrors& errors, const std::string& path) {
  for (const FieldError& error : errors) {
    if (error.path == path) return true;
  }
  return false;
}

// Catches a constant offset or a spurious term when there is nothing to correct.
TEST(AttitudeControllerTest, GivenZeroErrorAndZeroRateThenZeroTorque) {
  AttitudeController controller(AttitudeControllerConfig{});
  const Eigen::Quaterniond attitude = About(Eigen::Vector3d(1.0, 2.0, -0.5).normalized(), 0.8);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d torque = controller.Update(attitude, attitude, Eigen::Vector3d::Zero(), 0.001);
    EXPECT_EQ(torque, Eigen::Vector3d::Zero());
  }
}

// Catches a sign error, an axis swap or a wrong gain in tau = K_rate K_angle 2 sin(theta/2) on each axis.
TEST(AttitudeControllerTest, GivenSmallErrorAboutOneAxisWhenAtRestThenTorqueIsTheControlLawOnThatAxis) {
  const AttitudeControllerConfig config = DistinctGains();
  const double angle = 0.02;
  for (int axis = 0; axis < 3; ++axis) {
    AttitudeController controller(config);
    const Eigen::Vector3d unit = Eigen::Vector3d::Unit(axis);
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d torque =
          controller.Update(About(unit, sign * angle), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.001);
      const double expected =
          sign * config.rate_gain_n_m_s[axis] * config.angle_gain_1_s[axis] * 2.0 * std::sin(angle / 2.0);
      EXPECT_NEAR(torque[axis], expected, 1e-12) << "axis " << axis;
      EXPECT_NEAR((torque - torque[axis] * unit).norm(), 0.0, 1e-15) << "axis " << axis;
    }
  }
}

// Catches the error taken in the world frame (q_set q^-1) instead of the body frame (q^-1 q_set).
TEST(AttitudeControllerTest, GivenYawedVehicleWhenRollErrorInBodyThenTorqueAboutBodyX) {
  const AttitudeControllerConfig config = DistinctGains();
  AttitudeController controller(config);
  const Eigen::Quaterniond attitude = About(Eigen::Vector3d::UnitZ(), std::numbers::pi / 2.0);
  const Eigen::Quaterniond setpoint = attitude * About(Eigen::Vector3d::UnitX(), 0.02);
  const Eigen::Vector3d torque = controller.Update(setpoint, attitude, Eigen::Vector3d::Zero(), 0.001);
  EXPECT_NEAR(torque.x(), config.rate_gain_n_m_s[0] * config.angle_gain_1_s[0] * 2.0 * std::sin(0.01), 1e-12);
  EXPECT_NEAR(torque.y(), 0.0, 1e-12);
  EXPECT_NEAR(torque.z(), 0.0, 1e-12);
}

// Catches a missing sign(q_e,w): the long way round (350 degrees) instead of -10 degrees.
TEST(AttitudeControllerTest, GivenSetpointBeyondHalfTurnOrNegatedQuaternionThenTurnsTheShortWay) {
  const AttitudeControllerConfig config = DistinctGains();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const double short_way = -0.1;
  const double expected = config.rate_gain_n_m_s[2] * config.angle_gain_1_s[2] * 2.0 * std::sin(short_way / 2.0);
  {
    AttitudeController controller(config);
    const Eigen::Vector3d torque = controller.Update(About(z, 2.0 * std::numbers::pi + short_way),
                                                     Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.001);
    EXPECT_NEAR(torque.z(), expected, 1e-12);
  }
  {
    AttitudeController controller(config);
    const Eigen::Quaterniond q = About(z, short_way);
    const Eigen::Quaterniond negated(-q.w(), -q.x(), -q.y(), -q.z());  // the same rotation
    const Eigen::Vector3d torque =
        controller.Update(negated, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.001);
    EXPECT_NEAR(torque.z(), expected, 1e-12);
  }
}

// Catches a missing or one-sided clamp of the rate setpoint at max_rate_rad_s.
TEST(AttitudeControllerTest, GivenLargeErrorThenRateSetpointClampedToMaxRate) {
  const AttitudeControllerConfig config = DistinctGains();
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      AttitudeController controller(config);
      // 2.5 rad: K_angle 2 sin(1.25) >= 2 x 1.898 = 3.8 rad/s, past the 3 rad/s limit on every axis.
      const Eigen::Vector3d torque = controller.Update(About(Eigen::Vector3d::Unit(axis), sign * 2.5),
                                                       Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.001);
      EXPECT_NEAR(torque[axis], sign * config.rate_gain_n_m_s[axis] * config.max_rate_rad_s, 1e-12) << axis;
    }
  }
}

// Catches a rate term that adds to the rotation instead of opposing it (tau = -K_rate omega at zero error).
TEST(AttitudeControllerTest, GivenZeroErrorWhenRotatingThenTorqueOpposesTheRate) {
  const AttitudeControllerConfig config = DistinctGains();
  AttitudeController controller(config);
  const Eigen::Vector3d rate(0.4, -0.2, 0.1);
  const Eigen::Vector3d torque =
      controller.Update(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), rate, 0.001);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(torque[axis], -config.rate_gain_n_m_s[axis] * rate[axis], 1e-15) << axis;
  }
}

// Catches a wrong derivative cutoff (e.g. f instead of 2 pi f) or a damping term of the wrong sign:
// under a constant angular acceleration a the filtered d(omega)/dt is a first-order step response,
// a (1 - e^-1) at t = 1 / (2 pi f_c).
TEST(AttitudeControllerTest, GivenConstantAngularAccelerationThenDampingFollowsFirstOrderStepAtCutoff) {
  AttitudeControllerConfig config = DistinctGains();
  config.rate_derivative_cutoff_hz = 30.0;
  AttitudeController controller(config);
  const double tau = 1.0 / (2.0 * std::numbers::pi * config.rate_derivative_cutoff_hz);
  const int steps_per_tau = 20;
  const double dt = tau / steps_per_tau;
  const Eigen::Vector3d acceleration(2.0, -1.0, 0.5);
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  controller.Update(level, level, Eigen::Vector3d::Zero(), dt);  // first sample: no derivative yet
  for (const int taus : {1, 3}) {
    Eigen::Vector3d torque;
    Eigen::Vector3d rate;
    for (int k = (taus == 1 ? 1 : steps_per_tau + 1); k <= taus * steps_per_tau; ++k) {
      rate = acceleration * (k * dt);
      torque = controller.Update(level, level, rate, dt);
    }
    const double response = 1.0 - std::exp(-static_cast<double>(taus));
    for (int axis = 0; axis < 3; ++axis) {
      const double expected =
          -config.rate_gain_n_m_s[axis] * rate[axis] - config.rate_damping_n_m_s2[axis] * acceleration[axis] * response;
      EXPECT_NEAR(torque[axis], expected, 1e-9) << "axis " << axis << " at " << taus << " tau";
    }
  }
}

// Catches Validate() letting through a negative gain or a non-positive cutoff or rate limit.
TEST(AttitudeControllerTest, GivenNegativeGainOrZeroCutoffWhenValidateThenEachFieldNamed) {
  EXPECT_TRUE(AttitudeControllerConfig{}.Validate().empty());
  AttitudeControllerConfig config;
  config.angle_gain_1_s[1] = -1.0;
  config.rate_gain_n_m_s[2] = -0.1;
  config.rate_damping_n_m_s2[0] = -0.01;
  config.rate_derivative_cutoff_hz = 0.0;
  config.max_rate_rad_s = 0.0;
  const FieldErrors errors = config.Validate();
  EXPECT_EQ(errors.size(), 5U);
  EXPECT_TRUE(HasPath(errors, "angle_gain_1_s/1"));
  EXPECT_TRUE(HasPath(errors, "rate_gain_n_m_s/2"));
  EXPECT_TRUE(HasPath(errors, "rate_damping_n_m_s2/0"));
  EXPECT_TRUE(HasPath(errors, "rate_derivative_cutoff_hz"));
  EXPECT_TRUE(HasPath(errors, "max_rate_rad_s"));
}

}  // namespace
}  // namespace ridgeline::gnc
