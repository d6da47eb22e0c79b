// The flight loop over generated terrain: each flight's world comes from
// (campaign seed, flight index) when the world asks for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/flight_simulation.h"
#include "world/world_geometry.h"

namespace ridgeline::campaigns {
namespace {

sim::ScenarioSpec RollingTerrain() {
  sim::ScenarioSpec scenario;
  scenario.world.x_range_m = Eigen::Vector2d(-3.0, 15.0);
  scenario.world.y_range_m = Eigen::Vector2d(-3.0, 3.0);
  scenario.world.seed_per_flight = true;
  scenario.world.terrain.fbm.push_back({0.3, 8.0, 3, 0.5, 2.0});
  scenario.mission.speed_m_s = 1.0;
  scenario.mission.duration_s = 8.0;
  scenario.gnc.height.controller = gnc::HeightControllerKind::kCascade;
  return scenario;
}

TEST(WorldFlightTest, GivenRollingTerrainPerFlightThenFlightsSeeDifferentGroundAndFollowIt) {
  const sim::ScenarioSpec scenario = RollingTerrain();
  ASSERT_TRUE(scenario.Validate().empty());
  std::vector<double> first_terrain;
  for (std::uint64_t flight = 0; flight < 2; ++flight) {
    results::FlightTrace trace;
    const sim::FlightSummary summary = sim::FlyFlight(scenario, sim::FlightSeed{3, flight}, &trace);
    EXPECT_EQ(summary.outcome, results::FlightOutcome::kCompleted) << flight;
    // Given ground that undulates by decimetres, the clearance stays near 1.9 m.
    double lowest = 1e9;
    double terrain_low = 1e9;
    double terrain_high = -1e9;
    for (const auto& sample : trace) {
      lowest = std::min(lowest, sample.clearance_m);
      terrain_low = std::min(terrain_low, sample.terrain_height_m);
      terrain_high = std::max(terrain_high, sample.terrain_height_m);
    }
    EXPECT_GT(terrain_high - terrain_low, 0.05) << flight;
    EXPECT_GT(lowest, 1.3) << flight;
    if (flight == 0) {
      for (std::size_t k = 0; k < trace.size(); k += 500) first_terrain.push_back(trace[k].terrain_height_m);
    } else {
      bool differs = false;
      for (std::size_t k = 0, n = 0; n < first_terrain.size(); k += 500, ++n) {
        differs = differs || std::abs(trace[k].terrain_height_m - first_terrain[n]) > 1e-3;
      }
      EXPECT_TRUE(differs);
    }
  }
}

}  // namespace
}  // namespace ridgeline::campaigns
