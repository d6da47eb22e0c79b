#include "sim/flight_simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "campaigns/campaign_spec.h"
#include "test_support/test_paths.h"

namespace ridgeline::campaigns {
namespace {

sim::ScenarioSpec FlatHover(gnc::HeightControllerKind controller) {
  sim::ScenarioSpec scenario;
  scenario.world.x_range_m = Eigen::Vector2d(-5.0, 5.0);
  scenario.mission.speed_m_s = 0.0;
  scenario.mission.duration_s = 10.0;
  scenario.sensors.rangefinder.noise_std_m = 0.0;
  scenario.sensors.rangefinder.resolution_m = 0.0;
  scenario.sensors.imu.accel_noise_density_m_s2_sqrt_hz = 0.0;
  scenario.sensors.imu.gyro_noise_density_rad_s_sqrt_hz = 0.0;
  scenario.sensors.barometer.noise_std_m = 0.0;
  scenario.sensors.gnss.horizontal_noise_std_m = 0.0;
  scenario.sensors.gnss.vertical_noise_std_m = 0.0;
  scenario.sensors.gnss.horizontal_bias_std_m = 0.0;
  scenario.sensors.gnss.vertical_bias_std_m = 0.0;
  scenario.sensors.gnss.velocity_noise_std_m_s = 0.0;
  scenario.gnc.height.controller = controller;
  return scenario;
}

TEST(FlightSimulationTest, GivenNoiseOffWhenHoveringTenSecondsUnderEitherControllerThenHeightHoldsWithinOneMillimetre) {
  for (const gnc::HeightControllerKind controller :
       {gnc::HeightControllerKind::kPid, gnc::HeightControllerKind::kCascade}) {
    const sim::ScenarioSpec scenario = FlatHover(controller);
    ASSERT_TRUE(scenario.Validate().empty());
    results::FlightTrace trace;
    const sim::FlightSummary summary = sim::FlyFlight(scenario, sim::FlightSeed{1, 0}, &trace);
    EXPECT_EQ(summary.outcome, results::FlightOutcome::kCompleted);
    double worst = 0.0;
    for (const auto& sample : trace) worst = std::max(worst, std::abs(sample.clearance_m - 1.9));
    EXPECT_LT(worst, 1e-3) << EnumName(controller);
    EXPECT_NEAR(trace.back().time_s, 10.0, 1e-9);
  }
}

TEST(FlightSimulationTest, SameSeedGivesIdenticalFlightsAndAnotherSeedDiffers) {
  const CampaignSpec spec = LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json"));
  const sim::ScenarioSpec& scenario = spec.FindVariant("cascade")->scenario;
  const nlohmann::json a = sim::SummaryToJson(sim::FlyFlight(scenario, sim::FlightSeed{spec.seed, 3}));
  const nlohmann::json b = sim::SummaryToJson(sim::FlyFlight(scenario, sim::FlightSeed{spec.seed, 3}));
  const nlohmann::json c = sim::SummaryToJson(sim::FlyFlight(scenario, sim::FlightSeed{spec.seed, 4}));
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_NE(a.dump(), c.dump());
}

struct CartonResults {
  std::vector<double> adjustment_times;
  int unsettled = 0;
  int events = 0;
  int crashes = 0;
  double min_clearance = 1e9;
};

CartonResults FlyCarton(const CampaignSpec& spec, const std::string& variant) {
  CartonResults results;
  for (int flight = 0; flight < spec.flights; ++flight) {
    const sim::FlightSummary summary = sim::FlyFlight(spec.FindVariant(variant)->scenario,
                                                      sim::FlightSeed{spec.seed, static_cast<std::uint64_t>(flight)});
    results.crashes += summary.outcome == results::FlightOutcome::kCrashed;
    results.min_clearance = std::min(results.min_clearance, summary.metrics.min_clearance_m);
    for (const auto& event : summary.metrics.events) {
      ++results.events;
      if (event.settled) {
        results.adjustment_times.push_back(*event.adjustment_time_s);
      } else {
        ++results.unsettled;
      }
    }
  }
  return results;
}

TEST(FlightSimulationTest,
     GivenCartonBoxWithNoiseWhenBothControllersFlyTenPassesThenNoneTouchesAndCascadeAdjustsFaster) {
  const CampaignSpec spec = LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json"));
  const CartonResults pid = FlyCarton(spec, "pid");
  const CartonResults cascade = FlyCarton(spec, "cascade");
  // Each flight crosses the box once: a step up and a step down.
  EXPECT_EQ(pid.events, 20);
  EXPECT_EQ(cascade.events, 20);
  EXPECT_EQ(pid.crashes + cascade.crashes, 0);
  // Clearance stays well above the vehicle's half height (6 cm) over the box.
  EXPECT_GT(pid.min_clearance, 1.0);
  EXPECT_GT(cascade.min_clearance, 1.0);
  // The cascade settles every event; an unsettled PID event counts as slower than any settled one.
  EXPECT_EQ(cascade.unsettled, 0);
  const double cascade_worst = *std::max_element(cascade.adjustment_times.begin(), cascade.adjustment_times.end());
  for (double t : pid.adjustment_times) EXPECT_GT(t, cascade_worst);
  double cascade_mean = 0.0;
  for (double t : cascade.adjustment_times) cascade_mean += t / static_cast<double>(cascade.adjustment_times.size());
  double pid_mean = 0.0;
  for (double t : pid.adjustment_times) pid_mean += t / static_cast<double>(pid.adjustment_times.size());
  EXPECT_LT(cascade_mean, pid_mean);
}

// The terrain hold's range loss in the flight loop: a 3 s rangefinder
// dropout during which the vehicle crosses a 0.5 m step up; 3-5 s after the
// return the hold flies the current clearance (relock current) or the lock
// from the flat ground before the dropout (stale: c - 0.5 m).
TEST(FlightSimulationTest, GivenADropoutOverAStepWhenTheTerrainHoldRelocksThenStaleFliesTheOldLock) {
  for (const char* relock : {"current", "stale"}) {
    SCOPED_TRACE(relock);
    sim::ScenarioSpec scenario;
    scenario.world.x_range_m = Eigen::Vector2d(-2.0, 14.0);
    world::StepLayer step;
    step.position_m = 3.0;
    step.rise_m = 0.5;
    scenario.world.terrain.steps.push_back(step);
    scenario.mission.speed_m_s = 1.0;
    scenario.mission.set_clearance_m = 2.0;
    scenario.mission.duration_s = 10.0;
    scenario.sensors.rangefinder.dropout.windows_s = {{2.0, 5.0}};
    scenario.gnc.height.controller = gnc::HeightControllerKind::kAutopilot;
    scenario.gnc.estimator.name = gnc::EstimatorKind::kNavEkf;
    scenario.gnc.height.setpoint.mode = "terrain_hold";
    scenario.gnc.height.setpoint.range_timeout_s = 0.5;
    scenario.gnc.height.setpoint.relock = relock;
    results::FlightTrace trace;
    const sim::FlightSummary summary = sim::FlyFlight(scenario, sim::FlightSeed{1, 0}, &trace);
    ASSERT_EQ(summary.outcome, sim::FlightOutcome::kCompleted);
    double setpoint = 0.0, clearance = 0.0;
    int samples = 0;
    for (const auto& sample : trace) {
      if (sample.time_s < 8.0) continue;
      setpoint += sample.height_setpoint_m;
      clearance += sample.clearance_m;
      ++samples;
    }
    ASSERT_GT(samples, 0);
    const double expected = std::string(relock) == "stale" ? 2.0 - 0.5 : 2.0;
    EXPECT_NEAR(setpoint / samples, expected, 0.1);
    EXPECT_NEAR(clearance / samples, expected, 0.15);
  }
}

}  // namespace
}  // namespace ridgeline::campaigns
