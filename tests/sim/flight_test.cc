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

}  // namespace
}  // namespace ridgeline::sim
