// The staged flight (sim/flight.h): built once, stepped from outside,
// inspected between steps, and flown on to the same summary and trace as
// FlyFlight. Catches a step that depends on how it is driven (state kept in
// the loop instead of FlightData, a stage run twice or skipped when stepped
// in pieces) and a loop feedback chosen from the wrong estimator.
#include "sim/flight.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>
#include <vector>

#include "gnc/height_controller.h"
#include "vehicle/quadrotor_dynamics.h"

#include "campaigns/campaign_spec.h"
#include "sim/flight_simulation.h"
#include "test_support/test_paths.h"

namespace ridgeline::sim {
namespace {

const campaigns::CampaignSpec& CartonBox() {
  static const campaigns::CampaignSpec spec =
      campaigns::LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json"));
  return spec;
}

bool SameTrace(const results::FlightTrace& a, const results::FlightTrace& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].time_s != b[i].time_s || a[i].position_m != b[i].position_m || a[i].euler_rad != b[i].euler_rad ||
        a[i].height_estimate_m != b[i].height_estimate_m || a[i].thrust_command_n != b[i].thrust_command_n ||
        a[i].motor_speed_rad_s != b[i].motor_speed_rad_s || a[i].clearance_m != b[i].clearance_m) {
      return false;
    }
  }
  return true;
}

TEST(FlightTest, GivenAFlightSteppedToFiveSecondsAndInspectedWhenFlownOnThenItsRecordEqualsFlyFlights) {
  for (const char* variant : {"cascade", "cascade_nav_ekf", "pid"}) {
    const ScenarioSpec& scenario = CartonBox().FindVariant(variant)->scenario;
    const FlightSeed seed{CartonBox().seed, 2};
    const FlightWorld world(scenario, seed);
    Flight flight(scenario, seed, world, {}, FlightRecording::kTrace);
    const double dt = flight.model().dt_s;

    ASSERT_TRUE(flight.RunUntil(5.0)) << variant;
    // 5 s at dt: steps 0 .. 4999 taken, one trace sample each.
    EXPECT_EQ(flight.data().step, std::lround(5.0 / dt)) << variant;
    EXPECT_EQ(flight.data().trace.size(), static_cast<std::size_t>(std::lround(5.0 / dt))) << variant;
    EXPECT_NEAR(flight.time_s(), 5.0, 1e-12) << variant;
    // The vehicle flies the mission's track: after 5 s at speed v along +x
    // from the start it is within 0.2 m of x0 + v t and near the set clearance.
    const MissionSpec& mission = scenario.mission;
    const Eigen::Vector3d& position = flight.data().state.position_m;
    EXPECT_NEAR(position.x(), mission.start_xy_m.x() + mission.speed_m_s * 5.0, 0.2) << variant;
    EXPECT_NEAR(flight.data().trace.back().clearance_m, mission.set_clearance_m, 0.15) << variant;
    EXPECT_EQ(flight.data().summary.outcome, FlightOutcome::kCompleted);

    results::FlightTrace stepped_trace;
    const FlightSummary stepped = flight.Finish(&stepped_trace);
    EXPECT_TRUE(flight.ended());
    EXPECT_FALSE(flight.Step()) << "an ended flight takes no step";

    results::FlightTrace flown_trace;
    const FlightSummary flown = FlyFlight(scenario, seed, &flown_trace);
    EXPECT_EQ(SummaryToJson(stepped).dump(), SummaryToJson(flown).dump()) << variant;
    EXPECT_TRUE(SameTrace(stepped_trace, flown_trace)) << variant;
    EXPECT_EQ(stepped_trace.size(), static_cast<std::size_t>(std::lround(mission.duration_s / dt)) + 1);
  }
}

TEST(FlightTest, GivenMetricsOnlyRecordingThenNoTraceIsKeptAndTheSummaryEqualsTheTracedFlights) {
  const FlightSeed seed{CartonBox().seed, 2};
  for (const char* variant : {"pid", "cascade_nav_ekf"}) {
    const ScenarioSpec& scenario = CartonBox().FindVariant(variant)->scenario;
    const FlightWorld world(scenario, seed);
    Flight metrics_only(scenario, seed, world, {}, FlightRecording::kMetrics);
    results::FlightTrace none;
    const FlightSummary summary = metrics_only.Finish(&none);
    EXPECT_TRUE(none.empty()) << variant;
    EXPECT_EQ(metrics_only.data().series.size(), static_cast<std::size_t>(metrics_only.data().step)) << variant;

    results::FlightTrace trace;
    const FlightSummary traced = FlyFlight(scenario, seed, &trace);
    EXPECT_EQ(SummaryToJson(summary).dump(), SummaryToJson(traced).dump()) << variant;
    // The metrics of the trace, from the trace, are the ones the flight reported.
    const results::FlightMetrics from_trace =
        results::ComputeFlightMetrics(trace, scenario.mission.set_clearance_m, scenario.metrics,
                                      traced.crash ? results::TraceEnd::kContact : results::TraceEnd::kFlown);
    EXPECT_EQ(from_trace.min_clearance_m, summary.metrics.min_clearance_m) << variant;
    EXPECT_EQ(from_trace.p95_tracking_error_m, summary.metrics.p95_tracking_error_m) << variant;
    EXPECT_EQ(from_trace.events.size(), summary.metrics.events.size()) << variant;
  }
}

TEST(FlightTest, GivenTheEstimatorWhenBuiltThenTheLoopsFlyOnItsNavigationEstimateOnlyWhenItHasOne) {
  const FlightSeed seed{CartonBox().seed, 0};
  for (const auto& [variant, feedback] :
       {std::pair{"cascade", LoopFeedback::kTruth}, std::pair{"cascade_raw_range", LoopFeedback::kTruth},
        std::pair{"cascade_nav_ekf", LoopFeedback::kEstimate}}) {
    const ScenarioSpec& scenario = CartonBox().FindVariant(variant)->scenario;
    const FlightWorld world(scenario, seed);
    const Flight flight(scenario, seed, world);
    EXPECT_EQ(flight.loop_feedback(), feedback) << variant;
  }
}

TEST(FlightTest, GivenAStopTokenSetMidFlightWhenSteppedOnThenItStopsAtTheNextCheckWithoutTakingThatStep) {
  const ScenarioSpec& scenario = CartonBox().FindVariant("cascade")->scenario;
  const FlightSeed seed{CartonBox().seed, 0};
  const FlightWorld world(scenario, seed);
  std::atomic<bool> stop{false};
  FlightOptions options;
  options.stop = &stop;
  Flight flight(scenario, seed, world, options);
  ASSERT_TRUE(flight.RunUntil(0.5));
  stop = true;
  EXPECT_THROW(flight.RunUntil(2.0), FlightStopped);
  // Checked every kCheckEverySteps steps: the first check after 0.5 s is at step 1024.
  EXPECT_EQ(flight.data().step, FlightDeadline::kCheckEverySteps);
  EXPECT_EQ(flight.data().series.size(), static_cast<std::size_t>(FlightDeadline::kCheckEverySteps));
}

TEST(FlightTest, GivenAWallTimeLimitAlreadyPassedWhenSteppedThenTheFirstStepThrows) {
  const ScenarioSpec& scenario = CartonBox().FindVariant("cascade")->scenario;
  const FlightSeed seed{CartonBox().seed, 0};
  const FlightWorld world(scenario, seed);
  FlightOptions options;
  options.wall_time_limit_s = 1e-12;
  Flight flight(scenario, seed, world, options);
  std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_THROW(flight.Step(), FlightDeadlineExceeded);
  EXPECT_EQ(flight.data().step, 0);
  // Without a limit the same flight flies (the options are the only difference).
  Flight unlimited(scenario, seed, world);
  EXPECT_TRUE(unlimited.Step());
}

/// A height controller that records what the rig hands it and commands a
/// fixed thrust increment.
class RecordingController final : public gnc::HeightController {
 public:
  RecordingController(const gnc::ThrustLimits& limits, double increment, std::vector<gnc::HeightEstimate>* seen,
                      std::vector<double>* setpoints)
      : limits_(limits), increment_(increment), seen_(seen), setpoints_(setpoints) {}
  gnc::HeightCommand Update(double setpoint, const gnc::HeightEstimate& estimate, double /*dt_s*/) override {
    seen_->push_back(estimate);
    setpoints_->push_back(setpoint);
    return gnc::MakeHeightCommand(limits_, increment_, false, 0.0);
  }
  std::string name() const override { return "recording"; }

 private:
  gnc::ThrustLimits limits_;
  double increment_;
  std::vector<gnc::HeightEstimate>* seen_;
  std::vector<double>* setpoints_;
};

/// A flat-ground scenario for the rig: hover at `height_m`, ground effect on.
ScenarioSpec RigScenario(double height_m, double duration_s) {
  ScenarioSpec scenario;
  scenario.world.x_range_m = Eigen::Vector2d(-10.0, 10.0);
  scenario.world.y_range_m = Eigen::Vector2d(-10.0, 10.0);
  scenario.world.octomap_resolution_m = 0.5;
  scenario.world.terrain.resolution_m = 1.0;
  scenario.mission.start_xy_m = Eigen::Vector2d::Zero();
  scenario.mission.speed_m_s = 0.0;
  scenario.mission.set_clearance_m = height_m;
  scenario.mission.duration_s = duration_s;
  scenario.vehicle.ground_effect = true;
  return scenario;
}

TEST(FlightRigTest, GivenARigHoveringLowInGroundEffectWhenTheControllerHoldsTheTrimThenTheVehicleStaysPut) {
  // Given a rig 0.3 m above flat ground, where ground effect raises every
  // rotor's thrust by the factor f(0.3 m) > 1, and a controller that commands
  // zero increment (thrust = the rig's hover thrust),
  const ScenarioSpec scenario = RigScenario(0.3, 2.0);
  ASSERT_TRUE(scenario.Validate().empty());
  const FlightWorld world(scenario, FlightSeed{});
  std::vector<gnc::HeightEstimate> seen;
  std::vector<double> setpoints;
  FlightRig rig;
  rig.setpoint = 0.3;
  rig.make_height_controller = [&](const gnc::ThrustLimits& limits) {
    return std::make_unique<RecordingController>(limits, 0.0, &seen, &setpoints);
  };
  Flight flight(scenario, FlightSeed{}, world, rig);
  // then its hover thrust is m g / f and the rotors start at the speed giving it,
  const vehicle::VehicleModel& vehicle = scenario.vehicle;
  const double factor = vehicle::GroundEffectFactor(vehicle, 0.3);
  ASSERT_GT(factor, 1.01);
  EXPECT_DOUBLE_EQ(flight.model().thrust_limits.hover_thrust_n, vehicle.mass_kg * vehicle.gravity_m_s2 / factor);
  EXPECT_EQ(flight.loop_feedback(), LoopFeedback::kExact);
  EXPECT_EQ(flight.model().mode, FlightMode::kRig);
  // and over 2 s the vehicle neither sinks nor climbs (a hover thrust of m g,
  // untrimmed, would climb by (f - 1) g t^2 / 2 = several cm), and drifts
  // nowhere (level hold from rest).
  const FlightSummary summary = flight.Finish();
  EXPECT_EQ(summary.outcome, FlightOutcome::kCompleted);
  EXPECT_NEAR(flight.data().state.position_m.z(), 0.3, 1e-6);
  EXPECT_NEAR(flight.data().state.position_m.head<2>().norm(), 0.0, 1e-9);
  // The controller ran every step (the rig's IMU at the physics rate) on the
  // rig's setpoint and on the exact truth of that step.
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(flight.model().steps) + 1);  // steps 0 .. steps
  for (const double setpoint : setpoints) EXPECT_EQ(setpoint, 0.3);
  for (const gnc::HeightEstimate& estimate : seen) {
    EXPECT_TRUE(estimate.height_valid);
    EXPECT_NEAR(estimate.height_above_ground_m, 0.3, 1e-6);
    EXPECT_NEAR(estimate.vertical_velocity_m_s, 0.0, 1e-6);
    EXPECT_NEAR(estimate.vertical_acceleration_m_s2, 0.0, 1e-4);
  }
}

TEST(FlightRigTest, GivenAConstantThrustIncrementThenTheRigClimbsAtTheNewtonianAccelerationAndSeesItExactly) {
  // Given a rig at 5 m (ground effect off) commanding u = 0.001 more than
  // hover: thrust m g + K u, so after the motor lag the vehicle accelerates
  // up at K u / m (about 1.3 m/s^2),
  ScenarioSpec scenario = RigScenario(5.0, 3.0);
  scenario.vehicle.ground_effect = false;
  const FlightWorld world(scenario, FlightSeed{});
  std::vector<gnc::HeightEstimate> seen;
  std::vector<double> setpoints;
  FlightRig rig;
  rig.make_height_controller = [&](const gnc::ThrustLimits& limits) {
    return std::make_unique<RecordingController>(limits, 0.001, &seen, &setpoints);
  };
  Flight flight(scenario, FlightSeed{}, world, rig, {}, FlightRecording::kTrace);
  const double k_thrust = flight.model().thrust_limits.thrust_gain_n;
  const double expected = k_thrust * 0.001 / scenario.vehicle.mass_kg;
  ASSERT_TRUE(flight.RunUntil(2.0));
  // then after thirteen motor time constants the exact acceleration handed
  // to the controller is K u / m (motor lag settled),
  EXPECT_NEAR(seen.back().vertical_acceleration_m_s2, expected, 1e-4 * expected);
  // and each step it is handed the truth of that step: the trace's clearance
  // and vertical velocity, bit for bit.
  const results::FlightTrace& trace = flight.data().trace;
  ASSERT_EQ(seen.size(), trace.size());
  for (std::size_t k = 0; k < trace.size(); k += 97) {
    EXPECT_EQ(seen[k].height_above_ground_m, trace[k].clearance_m) << k;
    EXPECT_EQ(seen[k].vertical_velocity_m_s, trace[k].vertical_velocity_m_s) << k;
  }
  EXPECT_GT(trace.back().vertical_velocity_m_s, 0.9 * expected * 1.8);
}

TEST(FlightRigTest, GivenARigWithoutAControllerFactoryThenTheFlightIsRefused) {
  const ScenarioSpec scenario = RigScenario(5.0, 1.0);
  const FlightWorld world(scenario, FlightSeed{});
  FlightRig rig;
  rig.make_height_controller = [](const gnc::ThrustLimits&) { return std::unique_ptr<gnc::HeightController>(); };
  EXPECT_THROW(Flight(scenario, FlightSeed{}, world, rig), std::invalid_argument);
}

}  // namespace
}  // namespace ridgeline::sim
