#include "gnc/autopilot_height_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ridgeline::gnc {
namespace {

ThrustLimits Limits(double nominal_mass_kg) {
  ThrustLimits limits;
  limits.hover_thrust_n = nominal_mass_kg * 9.81;
  limits.min_thrust_n = 0.1 * limits.hover_thrust_n;
  limits.max_thrust_n = 2.5 * limits.hover_thrust_n;
  return limits;
}

/// Point mass z'' = T cos / m - g without motor lag; returns final height.
struct Flight {
  double height = 1.0, velocity = 0.0, acceleration = 0.0;
};

void Fly(AutopilotHeightController* controller, double true_mass_kg, double setpoint_m, double seconds, Flight* flight,
         double* max_velocity_setpoint = nullptr) {
  const double dt = 1e-3;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    HeightEstimate estimate;
    estimate.height_above_ground_m = flight->height;
    estimate.vertical_velocity_m_s = flight->velocity;
    estimate.vertical_acceleration_m_s2 = flight->acceleration;
    const HeightCommand command = controller->Update(setpoint_m, estimate, dt);
    if (max_velocity_setpoint)
      *max_velocity_setpoint = std::max(*max_velocity_setpoint, command.vertical_velocity_setpoint_m_s);
    flight->acceleration = command.collective_thrust_n / true_mass_kg - 9.81;
    flight->velocity += flight->acceleration * dt;
    flight->height += flight->velocity * dt;
  }
}

TEST(AutopilotHeightControllerTest, GivenHeavierVehicleWhenHoveringThenHoverThrustEstimateConvergesToTrueWeight) {
  const double nominal = 1.12, actual = 1.25;
  AutopilotHeightController controller(AutopilotHeightConfig{}, Limits(nominal));
  Flight flight;
  Fly(&controller, actual, 1.0, 30.0, &flight);
  EXPECT_NEAR(controller.hover_thrust_n(), actual * 9.81, 0.02 * actual * 9.81);
  EXPECT_NEAR(flight.height, 1.0, 0.01);
}

/// Largest |T_h - m g| / (m g) while the vehicle answers a 0.48 m step
/// after 8 s of hover (the estimator settled, as over the carton box).
/// The rotors lag as in the vehicle model: Omega' = (Omega_cmd - Omega) / Tm,
/// Tm = 0.153 s, thrust 4 cT Omega^2 (a first-order thrust lag only for small steps).
double HoverThrustExcursion(const AutopilotHeightConfig& config) {
  const double mass = 1.12, lag = 0.153, dt = 1e-3, ct = 1.394e-7;
  AutopilotHeightController controller(config, Limits(mass));
  Flight flight;
  double omega = std::sqrt(mass * 9.81 / (4.0 * ct)), worst = 0.0;
  for (int k = 0; k < 11000; ++k) {
    HeightEstimate estimate;
    estimate.height_above_ground_m = flight.height;
    estimate.vertical_velocity_m_s = flight.velocity;
    estimate.vertical_acceleration_m_s2 = flight.acceleration;
    const bool stepped = k >= 8000;
    const HeightCommand command = controller.Update(stepped ? 1.48 : 1.0, estimate, dt);
    const double omega_command = std::sqrt(command.collective_thrust_n / (4.0 * ct));
    omega += (omega_command - omega) * (1.0 - std::exp(-dt / lag));
    flight.acceleration = 4.0 * ct * omega * omega / mass - 9.81;
    flight.velocity += flight.acceleration * dt;
    flight.height += flight.velocity * dt;
    if (stepped) worst = std::max(worst, std::abs(controller.hover_thrust_n() / (mass * 9.81) - 1.0));
  }
  return worst;
}

TEST(AutopilotHeightControllerTest, GivenMotorLagWhenStepInHeightThenHoverThrustEstimateStaysAtTheWeight) {
  // Given the true mass (nothing to learn) and a thrust lagging its command by 0.153 s,
  AutopilotHeightConfig config;
  // when the estimator models the lag (default), the estimate stays within 0.2% of m g;
  EXPECT_LT(HoverThrustExcursion(config), 0.002);
  // comparing the raw command with the acceleration instead (PX4's model, for
  // fast motors) reads the lag as a hover-thrust change of over 1%.
  config.hover_thrust.thrust_time_constant_s = 0.0;
  EXPECT_GT(HoverThrustExcursion(config), 0.01);
}

TEST(AutopilotHeightControllerTest, GivenLargeStepThenVelocitySetpointRespectsClimbLimit) {
  AutopilotHeightConfig config;
  AutopilotHeightController controller(config, Limits(1.12));
  Flight flight;
  double max_setpoint = 0.0;
  Fly(&controller, 1.12, 10.0, 2.0, &flight, &max_setpoint);
  EXPECT_DOUBLE_EQ(max_setpoint, config.max_climb_rate_m_s);
  EXPECT_LE(flight.velocity, config.max_climb_rate_m_s * 1.2);
}

TEST(AutopilotHeightControllerTest, GivenTiltThenThrustIsDividedByCosTilt) {
  AutopilotHeightConfig config;
  config.estimate_hover_thrust = false;
  AutopilotHeightController level(config, Limits(1.12)), tilted(config, Limits(1.12));
  HeightEstimate estimate;
  estimate.height_above_ground_m = 1.0;
  const double level_thrust = level.Update(1.0, estimate, 1e-3).collective_thrust_n;
  estimate.cos_tilt = std::cos(0.3);
  const double tilted_thrust = tilted.Update(1.0, estimate, 1e-3).collective_thrust_n;
  EXPECT_NEAR(level_thrust, 1.12 * 9.81, 1e-9);
  EXPECT_NEAR(tilted_thrust, level_thrust / std::cos(0.3), 1e-9);
}

}  // namespace
}  // namespace ridgeline::gnc

#include "gnc/cascade_height_controller.h"
#include "gnc/single_loop_height_controller.h"

namespace ridgeline::gnc {
namespace {

TEST(HeightControllerRateLimitTest, GivenThrustRateLimitWhenSetpointStepsThenThrustSlewsAtTheLimit) {
  const ThrustLimits limits = Limits(1.12);
  CascadeHeightConfig cascade_config;
  cascade_config.max_thrust_rate_n_s = 20.0;
  SingleLoopHeightConfig pid_config;
  pid_config.max_thrust_rate_n_s = 20.0;
  CascadeHeightController cascade(cascade_config, limits);
  SingleLoopHeightController pid(pid_config, limits);
  HeightEstimate estimate;
  estimate.height_above_ground_m = 1.0;
  // Both loops start from hover thrust.
  // cppcheck-suppress duplicateAssignExpression
  double last_cascade = limits.hover_thrust_n, last_pid = limits.hover_thrust_n;
  for (int k = 0; k < 100; ++k) {
    const double c = cascade.Update(3.0, estimate, 1e-3).collective_thrust_n;
    const double p = pid.Update(3.0, estimate, 1e-3).collective_thrust_n;
    EXPECT_LE(std::abs(c - last_cascade), 20.0 * 1e-3 + 1e-9);
    EXPECT_LE(std::abs(p - last_pid), 20.0 * 1e-3 + 1e-9);
    last_cascade = c;
    last_pid = p;
  }
  // The cascade asks for far more than 2 N in 0.1 s, so it slewed all the way.
  EXPECT_NEAR(last_cascade - limits.hover_thrust_n, 2.0, 1e-6);
}

}  // namespace
}  // namespace ridgeline::gnc
