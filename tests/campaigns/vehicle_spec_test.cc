// Spec-level checks of the vehicle, sensor and wind sections.
#include <gtest/gtest.h>

#include <cmath>

#include "campaigns/campaign_spec.h"
#include "campaigns/spec_json.h"
#include "sim/flight_simulation.h"
#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::campaigns {
namespace {

nlohmann::json SpecWith(const nlohmann::json& scenario_extra) {
  nlohmann::json spec = nlohmann::json::parse(R"({
    "name": "t", "seed": 1, "flights": 1,
    "scenario": {
      "world": {"boxes": [{"center_xy_m": [4.6, 0.0], "size_m": [1.2, 0.8, 0.48]}]},
      "mission": {"start_xy_m": [0, 0], "heading_deg": 0, "speed_m_s": 0.5, "set_clearance_m": 1.9, "duration_s": 3}
    },
    "variants": {"only": {}}
  })");
  spec["scenario"].update(scenario_extra);
  return spec;
}

std::vector<std::string> Problems(const nlohmann::json& document) {
  try {
    ParseCampaignSpec(document, "spec.json");
  } catch (const SpecError& error) {
    return error.messages();
  }
  return {};
}

bool HasProblem(const std::vector<std::string>& problems, const std::string& text) {
  for (const std::string& problem : problems) {
    if (problem.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(VehicleSpecTest, GivenOutOfRangeSensorWindAndVehicleValuesThenEachIsRefusedWithItsJsonPath) {
  const std::vector<std::string> problems = Problems(SpecWith(nlohmann::json::parse(R"({
    "sensors": {
      "imu": {"gyro_noise_density_rad_s_sqrt_hz": -1.0},
      "gnss": {"rate_hz": 2000.0},
      "magnetometer": {"latency_s": -0.5},
      "barometer": {"drift_std_m": -0.1},
      "rangefinder": {"dropout": {"rate_per_s": -2.0}, "out_of_range_report": "never"}
    },
    "vehicle": {"failed_motor": 7},
    "wind": {"gusts": [{"start_s": 1.0, "duration_s": -1.0}]}
  })")));
  EXPECT_TRUE(HasProblem(problems, "spec.json: /scenario/sensors/imu/gyro_noise_density_rad_s_sqrt_hz: expected"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/gnss/rate_hz: expected a number in [0.001, 1000], found 2000"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/magnetometer/latency_s"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/barometer/drift_std_m"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/rangefinder/dropout/rate_per_s"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/rangefinder/out_of_range_report"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/vehicle/failed_motor"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/wind/gusts/0/duration_s"));
}

TEST(VehicleSpecTest, GivenWindWithoutAnyDragThenSpecIsRefusedBecauseTheWindCouldNotAct) {
  const std::vector<std::string> problems =
      Problems(SpecWith(nlohmann::json::parse(R"({"wind": {"mean_speed_m_s": 3.0}})")));
  EXPECT_TRUE(HasProblem(problems, "/scenario/wind: expected vehicle drag"));
}

TEST(VehicleSpecTest, GivenCrosswindGustAndDragWhenFlyingThenTheVehicleIsBlownDownwind) {
  const CampaignSpec calm = ParseCampaignSpec(SpecWith(nlohmann::json::parse(R"({
    "vehicle": {"drag_quadratic_n_s2_m2": [0.03, 0.03, 0.06], "drag_linear_n_s_m": [0.2, 0.2, 0.2]}
  })")),
                                              "spec.json");
  const CampaignSpec gusty = ParseCampaignSpec(SpecWith(nlohmann::json::parse(R"({
    "vehicle": {"drag_quadratic_n_s2_m2": [0.03, 0.03, 0.06], "drag_linear_n_s_m": [0.2, 0.2, 0.2]},
    "wind": {"gusts": [{"start_s": 0.5, "duration_s": 1.0, "amplitude_m_s": [0.0, 4.0, 0.0]}]}
  })")),
                                               "spec.json");
  results::FlightTrace calm_trace, gusty_trace;
  const sim::FlightSummary calm_summary = sim::FlyFlight(calm.variants[0].scenario, sim::FlightSeed{1, 0}, &calm_trace);
  const sim::FlightSummary gusty_summary =
      sim::FlyFlight(gusty.variants[0].scenario, sim::FlightSeed{1, 0}, &gusty_trace);
  EXPECT_EQ(calm_summary.outcome, results::FlightOutcome::kCompleted);
  EXPECT_EQ(gusty_summary.outcome, results::FlightOutcome::kCompleted);
  double push = 0.0;
  for (std::size_t k = 0; k < gusty_trace.size(); ++k) {
    push = std::max(push, gusty_trace[k].position_m[1] - calm_trace[k].position_m[1]);
  }
  EXPECT_GT(push, 0.01);  // blown toward +y by the 4 m/s gust
}

/// Displacement after `t` s of a body of mass `m` [kg], at rest at t = 0 in a
/// steady wind `w` [m/s] along one axis, under the documented drag law
/// m v' = D1 u + D2 |u| u with u = w - v (docs/vehicle.md, "Dynamics and
/// wind"). With a = D1 / m and s(t) = s0 exp(-a t), s0 = D2 |w| / (D1 + D2 |w|):
/// u(t) = w (1 - s0) exp(-a t) / (1 - s(t)) and
/// x(t) = w t - sign(w) (m / D2) ln((1 - s(t)) / (1 - s0)).
double DriftInSteadyWind(double m, double d1, double d2, double w, double t) {
  const double s0 = d2 * std::abs(w) / (d1 + d2 * std::abs(w));
  const double s = s0 * std::exp(-d1 / m * t);
  return w * t - std::copysign(m / d2, w) * std::log((1.0 - s) / (1.0 - s0));
}

double DriftSpeedInSteadyWind(double m, double d1, double d2, double w, double t) {
  const double s0 = d2 * std::abs(w) / (d1 + d2 * std::abs(w));
  const double decay = std::exp(-d1 / m * t);
  return w - w * (1.0 - s0) * decay / (1.0 - s0 * decay);
}

// The spec's drag coefficients reach the dynamics on the right axes and with
// the right law: a level vehicle with its rotors held at the hover speed, in
// a steady crosswind (+3 m/s east, -4 m/s north), drifts downwind on each
// axis as the closed-form solution of m v' = D1 u + D2 |u| u (different
// coefficients per axis). 2 s of RK4 at 1 kHz agree to 1e-6 m. Catches drag
// from v + wind instead of v - wind, D2 u^2 without the sign (the north wind
// is negative), x and y coefficients swapped, a dropped linear or quadratic
// term, and a spec array not reaching the model.
TEST(VehicleSpecTest, GivenSteadyCrosswindOnAHoveringVehicleThenTheDriftFollowsTheClosedFormDragSolution) {
  const CampaignSpec spec = ParseCampaignSpec(SpecWith(nlohmann::json::parse(R"({
    "vehicle": {"drag_quadratic_n_s2_m2": [0.03, 0.05, 0.06], "drag_linear_n_s_m": [0.2, 0.35, 0.2]}
  })")),
                                              "spec.json");
  const vehicle::VehicleModel& model = spec.variants[0].scenario.vehicle;
  const double m = 1.12;  // docs/vehicle.md Table 1 mass, the spec leaves the default
  vehicle::VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 20.0);
  const double hover = std::sqrt(m * 9.81 / (4.0 * 1.394e-7));
  state.motor_speed_rad_s.fill(hover);
  vehicle::VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  inputs.wind_velocity_m_s = Eigen::Vector3d(3.0, -4.0, 0.0);
  for (int k = 0; k < 2000; ++k) vehicle::Step(model, inputs, &state);
  ASSERT_NEAR(state.time_s, 2.0, 1e-9);
  EXPECT_NEAR(state.position_m.x(), DriftInSteadyWind(m, 0.2, 0.03, 3.0, 2.0), 1e-6);
  EXPECT_NEAR(state.position_m.y(), DriftInSteadyWind(m, 0.35, 0.05, -4.0, 2.0), 1e-6);
  EXPECT_NEAR(state.velocity_m_s.x(), DriftSpeedInSteadyWind(m, 0.2, 0.03, 3.0, 2.0), 1e-6);
  EXPECT_NEAR(state.velocity_m_s.y(), DriftSpeedInSteadyWind(m, 0.35, 0.05, -4.0, 2.0), 1e-6);
  EXPECT_NEAR(state.position_m.z(), 20.0, 1e-6);  // thrust still carries the weight
  EXPECT_LT(state.position_m.y(), -2.7);          // the closed form gives -2.724 m
}

// Hover speed from thrust balance in the dynamics, not from the production
// formula: bisect the rotor speed at which the vertical acceleration of a
// level vehicle is zero, for a spec with its own mass and thrust coefficient
// (1.5 kg, cT 2e-7: m g = 4 cT w^2 gives w = sqrt(1.5 x 9.81 / 8e-7) =
// 4288.79 rad/s). Catches HoverMotorSpeed and the thrust law disagreeing
// (a factor 4 vs 2, g omitted, a spec field not reaching the model).
TEST(VehicleSpecTest, GivenSpecMassAndThrustCoefficientThenHoverSpeedIsWhereTheVerticalAccelerationVanishes) {
  const CampaignSpec spec = ParseCampaignSpec(SpecWith(nlohmann::json::parse(R"({
    "vehicle": {"mass_kg": 1.5, "thrust_coefficient": 2e-7}
  })")),
                                              "spec.json");
  const vehicle::VehicleModel& model = spec.variants[0].scenario.vehicle;
  auto vertical_acceleration = [&](double speed) {
    vehicle::VehicleState state;
    state.position_m = Eigen::Vector3d(0.0, 0.0, 50.0);
    state.motor_speed_rad_s.fill(speed);
    vehicle::VehicleInputs inputs;
    inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
    return vehicle::ComputeDerivative(model, inputs, state).acceleration_m_s2.z();
  };
  double low = 1000.0, high = 9000.0;
  ASSERT_LT(vertical_acceleration(low), 0.0);
  ASSERT_GT(vertical_acceleration(high), 0.0);
  for (int k = 0; k < 60; ++k) {
    const double middle = 0.5 * (low + high);
    (vertical_acceleration(middle) < 0.0 ? low : high) = middle;
  }
  EXPECT_NEAR(low, 4288.79, 0.01);
  EXPECT_NEAR(model.HoverMotorSpeed(), low, 1e-6);
}

}  // namespace
}  // namespace ridgeline::campaigns
