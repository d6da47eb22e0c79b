#include "sim/world_extent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "campaigns/campaign_spec.h"
#include "sim/flight_simulation.h"
#include "sim/flight_world.h"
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

/// The undulating campaign's pid flight, its world built over the mission's reach.
sim::ScenarioSpec UndulatingInItsReach(double reach_m) {
  sim::ScenarioSpec scenario =
      LoadCampaignSpec(test::SourcePath("campaigns/specs/undulating.json")).variants.front().scenario;
  scenario.world.build = world::WorldBuild::kMissionReach;
  scenario.world.reach_m = reach_m;
  return scenario;
}

TEST(WorldExtentTest, AMissionReachIsTheTracksBoxGrownByReachAndMarginWithinTheExtent) {
  sim::ScenarioSpec scenario = CartonScenario(0.5, 18.0);  // x from 0 to 9 m in [-2, 12] x [-3, 3]
  EXPECT_FALSE(sim::MissionBuildRegion(scenario).has_value());
  scenario.world.build = world::WorldBuild::kMissionReach;
  scenario.world.reach_m = 1.0;
  const std::optional<world::BuildRegion> region = sim::MissionBuildRegion(scenario);
  ASSERT_TRUE(region.has_value());
  const double grow = 1.0 + kDefaultMargin_m;
  EXPECT_NEAR(region->low_m.x(), -grow, 1e-12);
  EXPECT_NEAR(region->high_m.x(), 9.0 + grow, 1e-12);
  EXPECT_NEAR(region->low_m.y(), -grow, 1e-12);
  EXPECT_NEAR(region->high_m.y(), grow, 1e-12);
  // The flyable region is the track's box grown by reach_m alone, so the
  // vehicle stays the margin inside what is built.
  const sim::FlyableRegion flyable = sim::MakeFlyableRegion(scenario);
  EXPECT_NEAR(flyable.low_m.x(), -1.0, 1e-12);
  EXPECT_NEAR(flyable.high_m.x(), 10.0, 1e-12);
  EXPECT_NEAR(flyable.high_m.y(), 1.0, 1e-12);
  EXPECT_FALSE(sim::PlannedTrackExit(scenario).has_value());
  // Heading 30 deg for 8 m: the box of (0, 0) -> (6.93, 4), cut by the extent
  // (y <= 3 m, less the margin for the flyable region).
  scenario.mission.heading_deg = 30.0;
  scenario.mission.speed_m_s = 1.0;
  scenario.mission.duration_s = 8.0;
  const world::BuildRegion slanted = *sim::MissionBuildRegion(scenario);
  EXPECT_NEAR(slanted.high_m.x(), 8.0 * std::cos(std::numbers::pi / 6.0) + grow, 1e-12);
  EXPECT_NEAR(slanted.high_m.y(), 3.0, 1e-12);
  EXPECT_NEAR(sim::MakeFlyableRegion(scenario).high_m.y(), 3.0 - kDefaultMargin_m, 1e-12);
}

TEST(WorldExtentTest, AFlightOverItsMissionReachFliesAsOverTheWholeExtent) {
  // Given the undulating flight (rough terrain, steps, obstacles) with its
  // world built over its reach only. Then the world holds fewer nodes and
  // the flight ends the same way with the same metrics: the terrain nodes
  // are the whole extent's, so only the rounding of the grid origin differs.
  sim::ScenarioSpec whole =
      LoadCampaignSpec(test::SourcePath("campaigns/specs/undulating.json")).variants.front().scenario;
  const sim::ScenarioSpec part = UndulatingInItsReach(1.0);
  const sim::FlightWorld whole_world(whole, sim::FlightSeed{5, 2});
  const sim::FlightWorld part_world(part, sim::FlightSeed{5, 2});
  EXPECT_LT(part_world.geometry->terrain.heights().size(), whole_world.geometry->terrain.heights().size());
  const sim::FlightSummary expected = sim::FlyFlight(whole, sim::FlightSeed{5, 2});
  const sim::FlightSummary got = sim::FlyFlight(part, sim::FlightSeed{5, 2});
  EXPECT_EQ(got.outcome, expected.outcome);
  EXPECT_EQ(got.outcome, results::FlightOutcome::kCompleted);
  const nlohmann::json a = sim::SummaryToJson(expected);
  const nlohmann::json b = sim::SummaryToJson(got);
  EXPECT_EQ(b["events"].size(), a["events"].size());
  int compared = 0;
  for (const auto& [key, value] : a.items()) {
    if (!value.is_number_float()) continue;
    EXPECT_NEAR(b[key].get<double>(), value.get<double>(), 1e-6 * (1.0 + std::abs(value.get<double>()))) << key;
    ++compared;
  }
  EXPECT_GT(compared, 5);
}

TEST(WorldExtentTest, AFlightBlownFurtherFromItsTrackThanItsReachEndsLeftWorld) {
  // A steady crosswind on a vehicle with drag holds it off its track (the
  // track loop has no integrator). With reach_m = 0.02 m it ends left_world
  // on the downwind side; with 1 m it completes.
  sim::ScenarioSpec scenario = UndulatingInItsReach(0.02);
  scenario.vehicle.drag_quadratic_n_s2_m2 = {0.03, 0.03, 0.06};
  scenario.wind.mean_speed_m_s = 4.0;
  scenario.wind.mean_direction_deg = 90.0;
  const sim::FlightSummary blown = sim::FlyFlight(scenario, sim::FlightSeed{5, 0});
  EXPECT_EQ(blown.outcome, results::FlightOutcome::kLeftWorld);
  ASSERT_TRUE(blown.world_exit.has_value());
  EXPECT_GT(blown.world_exit->position_m.y(), 0.02);
  scenario.world.reach_m = 1.0;
  EXPECT_EQ(sim::FlyFlight(scenario, sim::FlightSeed{5, 0}).outcome, results::FlightOutcome::kCompleted);
}

TEST(WorldExtentTest, ATenKilometreTrackOverAWideExtentIsValidOnlyAsAMissionReach) {
  // Given a 20 x 20 km extent at 5 cm voxels, 0.1 m terrain (1.6e11 voxel columns).
  sim::ScenarioSpec scenario = CartonScenario(5.0, 2000.0);
  scenario.world.x_range_m = Eigen::Vector2d(-10000.0, 10000.0);
  scenario.world.y_range_m = Eigen::Vector2d(-10000.0, 10000.0);
  scenario.world.terrain.resolution_m = 0.1;
  scenario.world.terrain.sinusoids.push_back({0.5, 40.0, 0.0, 0.0});
  const auto has = [](const FieldErrors& errors, const std::string& path, const std::string& text) {
    for (const FieldError& error : errors) {
      if (error.path == path && error.message.find(text) != std::string::npos) return true;
    }
    return false;
  };
  FieldErrors errors = scenario.Validate();
  EXPECT_TRUE(has(errors, "world/octomap_resolution_m", "over the corridor gives voxel columns")) << errors.size();
  // A 10 km track along x, built over its reach: 10.01 km x 11 m, 1.1e7 nodes.
  scenario.world.build = world::WorldBuild::kMissionReach;
  errors = scenario.Validate();
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors.front().path + ": " + errors.front().message);
  // The same track at 45 deg has a 7 x 7 km box: refused, naming the region
  // (its voxel columns are not limited: no OcTree is built for a flight).
  scenario.mission.heading_deg = 45.0;
  errors = scenario.Validate();
  EXPECT_TRUE(has(errors, "world/terrain/resolution_m", "over the region the mission reaches (")) << errors.size();
  EXPECT_FALSE(has(errors, "world/octomap_resolution_m", "")) << errors.size();
}

}  // namespace
}  // namespace ridgeline::campaigns
