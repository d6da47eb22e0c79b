#include "sim/world_extent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "campaigns/campaign_spec.h"
#include "sim/flight_simulation.h"
#include "test_support/test_paths.h"

namespace ridgeline::campaigns {
namespace {

// The default vehicle's box reach, hypot(0.352, 0.352), plus the Lidar-Lite's
// 4 mrad half cone at the 1.9 m set clearance.
const double kDefaultMargin_m = std::hypot(0.352, 0.352) + 1.9 * std::tan(0.004);

/// The carton-box world (x in [-2, 12] m, y in [-3, 3] m) flown at `speed` for `duration`.
sim::ScenarioSpec CartonScenario(double speed_m_s, double duration_s) {
  sim::ScenarioSpec scenario =
      LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json")).FindVariant("cascade")->scenario;
  scenario.mission.speed_m_s = speed_m_s;
  scenario.mission.duration_s = duration_s;
  return scenario;
}

TEST(WorldExtentTest, TheRegionIsTheExtentLessTheBoxReachAndTheBeamFootprint) {
  sim::ScenarioSpec scenario = CartonScenario(0.5, 18.0);
  sim::FlyableRegion region = sim::MakeFlyableRegion(scenario);
  EXPECT_NEAR(region.margin_m, kDefaultMargin_m, 1e-12);
  EXPECT_NEAR(region.low_m.x(), -2.0 + kDefaultMargin_m, 1e-12);
  EXPECT_NEAR(region.high_m.x(), 12.0 - kDefaultMargin_m, 1e-12);
  EXPECT_NEAR(region.low_m.y(), -3.0 + kDefaultMargin_m, 1e-12);
  EXPECT_NEAR(region.high_m.y(), 3.0 - kDefaultMargin_m, 1e-12);
  // A sensor 0.3 m forward, pitched 10 deg, under a 1 x 0.2 m box.
  scenario.sensors.rangefinder.mount_position_body_m = {0.3, 0.0, -0.1};
  scenario.sensors.rangefinder.mount_pitch_deg = -10.0;
  scenario.vehicle.collision_half_extents_m = {0.5, 0.1, 0.05};
  region = sim::MakeFlyableRegion(scenario);
  EXPECT_NEAR(region.margin_m, std::hypot(0.5, 0.1) + 0.3 + 1.9 * std::tan(10.0 * std::numbers::pi / 180.0 + 0.004),
              1e-12);
}

TEST(WorldExtentTest, APlannedTrackLeavesWhereItCrossesTheRegionsEdge) {
  // The flight: 1.5 m/s for 14 s from x = 0 toward x = 12 m.
  const std::optional<sim::TrackExit> fast = sim::PlannedTrackExit(CartonScenario(1.5, 14.0));
  ASSERT_TRUE(fast.has_value());
  EXPECT_NEAR(fast->time_s, (12.0 - kDefaultMargin_m) / 1.5, 1e-12);  // 7.66 s
  EXPECT_NEAR(fast->position_m.x(), 12.0 - kDefaultMargin_m, 1e-12);
  EXPECT_NEAR(fast->position_m.y(), 0.0, 1e-12);
  // The shipped flight (0.5 m/s for 18 s ends at x = 9 m) stays inside.
  EXPECT_FALSE(sim::PlannedTrackExit(CartonScenario(0.5, 18.0)).has_value());
  // Heading 90 deg at 1 m/s: the y edge, at t = 3 - margin.
  sim::ScenarioSpec north = CartonScenario(1.0, 10.0);
  north.mission.heading_deg = 90.0;
  const std::optional<sim::TrackExit> side = sim::PlannedTrackExit(north);
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR(side->time_s, 3.0 - kDefaultMargin_m, 1e-9);
  EXPECT_NEAR(side->position_m.y(), 3.0 - kDefaultMargin_m, 1e-9);
  // A start closer to the edge than the margin leaves at once.
  sim::ScenarioSpec edge = CartonScenario(0.0, 10.0);
  edge.mission.start_xy_m = Eigen::Vector2d(11.8, 0.0);
  const std::optional<sim::TrackExit> at_start = sim::PlannedTrackExit(edge);
  ASSERT_TRUE(at_start.has_value());
  EXPECT_EQ(at_start->time_s, 0.0);
}

TEST(WorldExtentTest, LeavingTracksListsEveryVariantsFlightsAsRanges) {
  sim::LeavingTracks leaving;
  const sim::ScenarioSpec fast = CartonScenario(1.5, 14.0);
  const sim::ScenarioSpec slow = CartonScenario(0.5, 14.0);
  for (int flight : {0, 2, 3, 4, 7}) leaving.Check(flight, flight, "cascade", fast);
  leaving.Check(5, 5, "cascade", slow);
  leaving.Check(0, 9, "pid", fast);
  EXPECT_EQ(leaving.count(), 15);
  const std::string warning = leaving.Warning("spec.json");
  EXPECT_NE(warning.find("spec.json: "), std::string::npos) << warning;
  EXPECT_NE(warning.find("15 (flight, variant) pairs"), std::string::npos) << warning;
  EXPECT_NE(warning.find("variant cascade: flights 0, 2-4, 7;"), std::string::npos) << warning;
  EXPECT_NE(warning.find("variant pid: flights 0-9;"), std::string::npos) << warning;
  EXPECT_NE(warning.find("first: flight 0 of cascade"), std::string::npos) << warning;
  EXPECT_EQ(sim::LeavingTracks().Warning("spec.json"), "");
}

TEST(WorldExtentTest, GivenAFlightForcedPastTheEdgeThenItEndsLeftWorldThereNotCrashed) {
  // Over the edge of the carton-box world the old flight lost its range
  // (the map ends at x = 12 m), sank on a coasting estimate and crashed into
  // ground only the truth saw.
  const sim::ScenarioSpec scenario = CartonScenario(1.5, 14.0);
  results::FlightTrace trace;
  const sim::FlightSummary summary = sim::FlyFlight(scenario, sim::FlightSeed{20210201, 0}, &trace);
  EXPECT_EQ(summary.outcome, results::FlightOutcome::kLeftWorld);
  EXPECT_FALSE(summary.crash.has_value());
  ASSERT_TRUE(summary.world_exit.has_value());
  const double edge_m = 12.0 - kDefaultMargin_m;
  // The track controller holds the vehicle on its moving reference to a few centimetres.
  EXPECT_NEAR(summary.world_exit->time_s, edge_m / 1.5, 0.05);
  EXPECT_GT(summary.world_exit->position_m.x(), edge_m);
  EXPECT_LT(summary.world_exit->position_m.x(), edge_m + 1.5 * 0.002);  // within two physics steps
  EXPECT_EQ(summary.flown_s, summary.world_exit->time_s);
  EXPECT_EQ(trace.back().time_s, summary.world_exit->time_s);
  // Up to the end, the truth and the rangefinder saw the same ground: every
  // range sample is valid and agrees with the true clearance (but for the
  // samples held across a box edge, at most one 2.5 ms range period each).
  int checked = 0;
  int disagreeing = 0;
  for (const results::TraceSample& sample : trace) {
    ASSERT_TRUE(sample.range_valid) << "t = " << sample.time_s;
    disagreeing += std::abs(sample.range_m - sample.clearance_m) > 0.2 ? 1 : 0;
    ++checked;
  }
  EXPECT_GT(checked, 7000);
  EXPECT_LE(disagreeing, 20);
  const nlohmann::json json = sim::SummaryToJson(summary);
  EXPECT_EQ(json["outcome"], "left_world");
  EXPECT_FALSE(json["crashed"].get<bool>());
  EXPECT_EQ(json["left_world"]["t_s"].get<double>(), summary.world_exit->time_s);
  EXPECT_EQ(json["left_world"]["position_m"][0].get<double>(), summary.world_exit->position_m.x());
}

TEST(WorldExtentTest, AFlightThatStaysInItsWorldHasNoExitKey) {
  const sim::FlightSummary summary = sim::FlyFlight(CartonScenario(0.5, 4.0), sim::FlightSeed{20210201, 0});
  EXPECT_EQ(summary.outcome, results::FlightOutcome::kCompleted);
  EXPECT_FALSE(summary.world_exit.has_value());
  EXPECT_FALSE(sim::SummaryToJson(summary).contains("left_world"));
}

}  // namespace
}  // namespace ridgeline::campaigns
