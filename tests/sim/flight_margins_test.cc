// The crash and divergence margins a flight measures (sim::FlightSummary),
// against the geometry of a hover at a known height and consistent with the
// outcome of a flight into a wall and of a flight past its tilt limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "campaigns/campaign_spec.h"
#include "sim/flight_simulation.h"
#include "test_support/test_paths.h"

namespace ridgeline::sim {
namespace {

ScenarioSpec QuietHover() {
  ScenarioSpec scenario;
  scenario.world.x_range_m = Eigen::Vector2d(-5.0, 5.0);
  scenario.mission.speed_m_s = 0.0;
  scenario.mission.duration_s = 4.0;
  scenario.sensors.rangefinder.noise_std_m = 0.0;
  scenario.sensors.rangefinder.resolution_m = 0.0;
  scenario.sensors.imu.accel_noise_density_m_s2_sqrt_hz = 0.0;
  scenario.sensors.imu.gyro_noise_density_rad_s_sqrt_hz = 0.0;
  scenario.sensors.barometer.noise_std_m = 0.0;
  scenario.gnc.height.controller = gnc::HeightControllerKind::kCascade;
  return scenario;
}

TEST(FlightMarginsTest, GivenAHoverAtSetClearanceOverFlatGroundThenTheCrashMarginIsTheHeightOfTheBoxBottom) {
  ScenarioSpec scenario = QuietHover();
  scenario.metrics.clearance_3d_range_m = 3.0;  // the 3D distance is computed the whole flight
  ASSERT_TRUE(scenario.Validate().empty());
  results::FlightTrace trace;
  const FlightSummary summary = FlyFlight(scenario, FlightSeed{1, 0}, &trace);
  ASSERT_EQ(summary.outcome, results::FlightOutcome::kCompleted);
  // Level over the plane z = 0: the box bottom is z - 0.06 m; the hover
  // holds 1.9 m to 1 mm (FlightSimulationTest), and its tilt is < 1e-3 rad,
  // which lowers a corner by less than 0.352 * 1e-3 m.
  double lowest_z = 1e9;
  for (const results::TraceSample& sample : trace) lowest_z = std::min(lowest_z, sample.position_m[2]);
  EXPECT_NEAR(summary.crash_margin_m, lowest_z - 0.06, 4e-4);
  EXPECT_NEAR(summary.crash_margin_m, 1.84, 2e-3);
  EXPECT_GT(summary.divergence_margin, 0.9);
  // With the default 1 m range the 3D distance is never computed: the
  // margin is the least vertical clearance, the height of the vehicle over
  // the plane, an upper bound of the 3D distance (graded, not a cap).
  const double above_range = FlyFlight(QuietHover(), FlightSeed{1, 0}).crash_margin_m;
  EXPECT_DOUBLE_EQ(above_range, lowest_z);
  EXPECT_GT(above_range, summary.crash_margin_m);
}

TEST(FlightMarginsTest, GivenAFlightIntoAWallThenItCrashesWithACrashMarginAtMostZero) {
  ScenarioSpec scenario = QuietHover();
  scenario.world.x_range_m = Eigen::Vector2d(-2.0, 12.0);
  scenario.mission.speed_m_s = 1.0;
  scenario.mission.duration_s = 6.0;
  world::BoxObstacle wall;
  wall.center_xy_m = {3.0, 0.0};
  wall.size_m = {0.4, 4.0, 4.0};  // taller than the flight: the vertical clearance never sees it coming
  scenario.world.boxes = {wall};
  ASSERT_TRUE(scenario.Validate().empty());
  const FlightSummary summary = FlyFlight(scenario, FlightSeed{1, 0});
  ASSERT_EQ(summary.outcome, results::FlightOutcome::kCrashed);
  EXPECT_LE(summary.crash_margin_m, 0.0);
  // First contact is caught within one step: at 1 m/s, at most 1 mm deep.
  EXPECT_GT(summary.crash_margin_m, -2e-3);
}

TEST(FlightMarginsTest, GivenATiltLimitTheFlightExceedsThenItDivergesWithADivergenceMarginAtMostZero) {
  // The carton-box flight with its sensor noise: the attitude loop moves the vehicle by more than 0.05 deg.
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json"));
  ScenarioSpec scenario = spec.FindVariant("cascade")->scenario;
  const FlightSummary completed = FlyFlight(scenario, FlightSeed{spec.seed, 0});
  ASSERT_EQ(completed.outcome, results::FlightOutcome::kCompleted);
  EXPECT_GT(completed.divergence_margin, 0.0);
  EXPECT_LT(completed.divergence_margin, 1.0);
  EXPECT_GT(completed.crash_margin_m, 0.0);
  scenario.divergence.max_tilt_deg = 0.05;
  ASSERT_TRUE(scenario.Validate().empty());
  const FlightSummary diverged = FlyFlight(scenario, FlightSeed{spec.seed, 0});
  ASSERT_EQ(diverged.outcome, results::FlightOutcome::kDiverged) << diverged.divergence_margin;
  EXPECT_LE(diverged.divergence_margin, 0.0);
  EXPECT_GT(diverged.divergence_margin, -0.1);  // caught at the first step past the limit
}

}  // namespace
}  // namespace ridgeline::sim
