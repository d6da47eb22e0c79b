// Terrain-step events on every kind of terrain (docs/metrics.md): the same
// 0.48 m step flown as a box, as a `steps` layer and as a DEM escarpment, and
// a crash whose contact is in the clearance metrics.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/flight_simulation.h"

namespace ridgeline::campaigns {
namespace {

constexpr double kUpEdge_m = 4.0;
constexpr double kDownEdge_m = 5.2;
constexpr double kRise_m = 0.48;

/// The carton-box experiment (0.5 m/s, 1.9 m set clearance, cascade) over flat
/// ground with a 1.2 m long plateau of 0.48 m across the whole corridor.
sim::ScenarioSpec Plateau() {
  sim::ScenarioSpec scenario;
  scenario.world.x_range_m = Eigen::Vector2d(-2.0, 12.0);
  scenario.world.y_range_m = Eigen::Vector2d(-3.0, 3.0);
  scenario.world.ceiling_m = 6.0;
  scenario.mission.duration_s = 16.0;
  scenario.gnc.height.controller = gnc::HeightControllerKind::kCascade;
  return scenario;
}

sim::ScenarioSpec AsBox() {
  sim::ScenarioSpec scenario = Plateau();
  world::BoxObstacle box;
  box.center_xy_m = Eigen::Vector2d(0.5 * (kUpEdge_m + kDownEdge_m), 0.0);
  box.size_m = Eigen::Vector3d(kDownEdge_m - kUpEdge_m, 6.0, kRise_m);
  scenario.world.boxes.push_back(box);
  return scenario;
}

sim::ScenarioSpec AsStepsLayer() {
  sim::ScenarioSpec scenario = Plateau();
  world::StepLayer up;
  up.position_m = kUpEdge_m;
  up.rise_m = kRise_m;
  world::StepLayer down;
  down.position_m = kDownEdge_m;
  down.rise_m = -kRise_m;
  scenario.world.terrain.steps = {up, down};  // transition 0: cliffs as sharp as the 0.1 m grid
  return scenario;
}

/// An ESRI ASCII grid of 0.1 m cells in UTM zone 33N (metres) whose cells
/// centred on the plateau hold 0.48 m; world (0, 0) is UTM (500000, 4000000),
/// and the cell centres lie on the terrain grid's nodes, so the escarpment is
/// spread over one grid cell, as a `steps` cliff is.
sim::ScenarioSpec AsDem(const std::filesystem::path& dir) {
  const auto grid = dir / "plateau.asc";
  const int columns = 151;  // centres at world x -2.5, -2.4, .. 12.5
  const int rows = 71;      // centres at world y -3.5 .. 3.5
  std::ofstream out(grid);
  out << "ncols " << columns << "\nnrows " << rows << "\nxllcorner 499997.45\nyllcorner 3999996.45\ncellsize 0.1\n"
      << "NODATA_value -9999\n";
  for (int row = 0; row < rows; ++row) {
    for (int column = 0; column < columns; ++column) {
      const double x = -2.5 + column * 0.1;  // nodes at the up edge and 0.1 m short of the down edge are high
      out << (x > kUpEdge_m - 0.05 && x < kDownEdge_m - 0.05 ? kRise_m : 0.0) << (column + 1 < columns ? " " : "\n");
    }
  }
  out.close();
  std::ofstream(dir / "plateau.prj")
      << R"(PROJCS["WGS_1984_UTM_Zone_33N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",)"
      << R"(SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],)"
      << R"(PROJECTION["Transverse_Mercator"],PARAMETER["False_Easting",500000.0],PARAMETER["False_Northing",0.0],)"
      << R"(PARAMETER["Central_Meridian",15.0],PARAMETER["Scale_Factor",0.9996],PARAMETER["Latitude_Of_Origin",0.0],)"
      << R"(UNIT["Meter",1.0]])";
  sim::ScenarioSpec scenario = Plateau();
  scenario.world.terrain.dem_file = grid.string();
  scenario.world.terrain.dem_origin_xy = Eigen::Vector2d(500000.0, 4000000.0);
  return scenario;
}

class TerrainStepEventsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("ridgeline_step_events_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(TerrainStepEventsTest, GivenTheSameStepAsBoxStepsLayerAndDemThenEventsAndAdjustmentTimesAgree) {
  // Given the same 0.48 m plateau as a box (a vertical face), a `steps` layer and a
  // DEM (both cliffs spread over the 0.1 m grid), flown with the same seed, then each
  // gives one step up at the up edge and one step down at the down edge of the full
  // height, and adjustment times within 0.1 s of the box's (docs/metrics.md).
  const std::vector<std::pair<std::string, sim::ScenarioSpec>> worlds = {
      {"box", AsBox()}, {"steps", AsStepsLayer()}, {"dem", AsDem(dir_)}};
  std::vector<sim::FlightSummary> flights;
  for (const auto& [name, scenario] : worlds) {
    ASSERT_TRUE(scenario.Validate().empty()) << name;
    flights.push_back(sim::FlyFlight(scenario, sim::FlightSeed{20210201, 0}));
    const sim::FlightSummary& summary = flights.back();
    EXPECT_EQ(summary.outcome, results::FlightOutcome::kCompleted) << name;
    ASSERT_EQ(summary.metrics.events.size(), 2u) << name;
    const results::TerrainStepEvent& up = summary.metrics.events[0];
    const results::TerrainStepEvent& down = summary.metrics.events[1];
    EXPECT_EQ(up.kind, "step_up") << name;
    EXPECT_EQ(down.kind, "step_down") << name;
    EXPECT_NEAR(up.step_m, kRise_m, 1e-6) << name;
    EXPECT_NEAR(down.step_m, -kRise_m, 1e-6) << name;
    // The event is where the terrain has risen by the 0.1 m threshold: within one grid cell of the edge.
    EXPECT_NEAR(up.x_m, kUpEdge_m, 0.1) << name;
    EXPECT_NEAR(down.x_m, kDownEdge_m, 0.1) << name;
    for (const results::TerrainStepEvent& event : summary.metrics.events) {
      ASSERT_TRUE(event.settled) << name << " " << event.kind;
    }
  }
  for (std::size_t w = 1; w < flights.size(); ++w) {
    for (std::size_t e = 0; e < 2; ++e) {
      EXPECT_NEAR(*flights[w].metrics.events[e].adjustment_time_s, *flights[0].metrics.events[e].adjustment_time_s, 0.1)
          << worlds[w].first << " event " << e;
    }
  }
}

TEST_F(TerrainStepEventsTest, GivenACrashIntoAWallThenTheMinimumClearancesAreTheContact) {
  // Given a 3 m high wall across the track, flown into at 1.9 m clearance (the ray
  // straight down never sees it before the contact), then the crash is in the
  // clearance metrics: both minimum clearances are 0, and the contact is below the floor.
  sim::ScenarioSpec scenario = Plateau();
  world::BoxObstacle wall;
  wall.center_xy_m = Eigen::Vector2d(3.0, 0.0);
  wall.size_m = Eigen::Vector3d(0.5, 6.0, 3.0);
  scenario.world.boxes.push_back(wall);
  ASSERT_TRUE(scenario.Validate().empty());
  const sim::FlightSummary summary = sim::FlyFlight(scenario, sim::FlightSeed{20210201, 0});
  ASSERT_EQ(summary.outcome, results::FlightOutcome::kCrashed);
  EXPECT_EQ(summary.metrics.min_clearance_m, 0.0);
  EXPECT_EQ(summary.metrics.min_clearance_3d_m, 0.0);
  EXPECT_GT(summary.metrics.time_below_floor_s, 0.0);
  const nlohmann::json json = sim::SummaryToJson(summary);
  EXPECT_EQ(json["min_clearance_m"], 0.0);
}

}  // namespace
}  // namespace ridgeline::campaigns
