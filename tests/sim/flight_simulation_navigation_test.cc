// Scenario tests of sim::FlyFlight (sim/flight_simulation.h) with the
// navigation EKF flying the attitude and track loops: the carton box of the
// shipped campaign, with and without rangefinder faults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "campaigns/campaign_spec.h"
#include "sim/flight_simulation.h"
#include "test_support/test_paths.h"

namespace ridgeline::campaigns {
namespace {

constexpr int kFlights = 5;

const CampaignSpec& CartonBox() {
  static const CampaignSpec spec = LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json"));
  return spec;
}

struct EdgeFigures {
  double worst_velocity_error_m_s = 0.0;    ///< max |w_est - w_true| within [edge - 0.05, edge + 0.5] s.
  double worst_height_error_after_m = 0.0;  ///< max |h_est - clearance| within [edge + 0.2, edge + 0.5] s.
  int events = 0;
  long terrain_resets = 0;
  int crashes = 0;
};

EdgeFigures FlyEdges(const std::string& variant) {
  EdgeFigures figures;
  for (int flight = 0; flight < kFlights; ++flight) {
    results::FlightTrace trace;
    const sim::FlightSummary summary =
        sim::FlyFlight(CartonBox().FindVariant(variant)->scenario,
                       sim::FlightSeed{CartonBox().seed, static_cast<std::uint64_t>(flight)}, &trace);
    figures.crashes += summary.outcome == results::FlightOutcome::kCrashed ? 1 : 0;
    figures.terrain_resets += summary.terrain_resets;
    for (const results::TerrainStepEvent& event : summary.metrics.events) {
      ++figures.events;
      for (const results::TraceSample& sample : trace) {
        const double since = sample.time_s - event.time_s;
        if (since >= -0.05 && since <= 0.5) {
          figures.worst_velocity_error_m_s =
              std::max(figures.worst_velocity_error_m_s,
                       std::abs(sample.vertical_velocity_estimate_m_s - sample.vertical_velocity_m_s));
        }
        if (since >= 0.2 && since <= 0.5) {
          figures.worst_height_error_after_m =
              std::max(figures.worst_height_error_after_m, std::abs(sample.height_estimate_m - sample.clearance_m));
        }
      }
    }
  }
  return figures;
}

TEST(FlightSimulationNavigationTest, GivenCartonBoxUnderNavEkfThenTerrainEstimateStepsWithoutVerticalVelocitySpike) {
  // Given the shipped carton-box flights with nav_ekf flying attitude, track and height.
  const EdgeFigures nav = FlyEdges("cascade_nav_ekf");
  const EdgeFigures raw = FlyEdges("cascade_raw_range");
  std::cout << "edges: nav_ekf worst |w_est - w| " << nav.worst_velocity_error_m_s
            << " m/s, worst |h_est - h| 0.2-0.5 s after " << nav.worst_height_error_after_m << " m, terrain resets "
            << nav.terrain_resets << " over " << nav.events << " edges; raw_range worst |w_est - w| "
            << raw.worst_velocity_error_m_s << " m/s\n";
  // Then every box edge is crossed (two per flight), nothing touches,
  ASSERT_EQ(nav.events, 2 * kFlights);
  EXPECT_EQ(nav.crashes, 0);
  // the terrain estimate takes the 0.48 m step (a terrain reset per edge, and
  // the clearance estimate back within 0.1 m of the truth 0.2 s after the edge),
  EXPECT_GE(nav.terrain_resets, 2 * kFlights);
  EXPECT_LT(nav.worst_height_error_after_m, 0.1);
  // while the vertical-velocity estimate stays within the stated 0.05 m/s of
  // the true vertical velocity around each edge; the raw range differential
  // shows the edge as a spike of metres per second.
  EXPECT_LT(nav.worst_velocity_error_m_s, 0.05);
  EXPECT_GT(raw.worst_velocity_error_m_s, 1.0);
}

/// The carton box with the rangefinder faults of the vehicle model switched on.
sim::ScenarioSpec WithRangefinderFaults(sim::ScenarioSpec scenario) {
  vehicle::RangefinderConfig& rangefinder = scenario.sensors.rangefinder;
  rangefinder.spurious.rate_per_s = 4.0;  // single wild returns, uniform in [0.05, 40] m
  rangefinder.dropout.rate_per_s = 1.0;   // missing returns for 0.3 s
  rangefinder.dropout.duration_s = 0.3;
  rangefinder.stuck.rate_per_s = 0.3;  // output frozen for 0.2 s
  rangefinder.stuck.duration_s = 0.2;
  return scenario;
}

struct FaultFigures {
  double min_clearance_m = 1e9;
  double max_tracking_error_m = 0.0;
  double max_rms_tracking_error_m = 0.0;
  int crashes = 0;
  long range_rejected = 0;
};

FaultFigures FlyWithFaults(const std::string& variant, bool faults) {
  FaultFigures figures;
  const sim::ScenarioSpec& base = CartonBox().FindVariant(variant)->scenario;
  const sim::ScenarioSpec scenario = faults ? WithRangefinderFaults(base) : base;
  for (int flight = 0; flight < kFlights; ++flight) {
    const sim::FlightSummary summary =
        sim::FlyFlight(scenario, sim::FlightSeed{CartonBox().seed, static_cast<std::uint64_t>(flight)});
    figures.crashes += summary.outcome == results::FlightOutcome::kCrashed ? 1 : 0;
    figures.min_clearance_m = std::min(figures.min_clearance_m, summary.metrics.min_clearance_m);
    figures.max_tracking_error_m = std::max(figures.max_tracking_error_m, summary.metrics.max_tracking_error_m);
    figures.max_rms_tracking_error_m = std::max(figures.max_rms_tracking_error_m, summary.metrics.rms_tracking_error_m);
    figures.range_rejected += summary.range_samples_rejected;
  }
  return figures;
}

TEST(FlightSimulationNavigationTest,
     GivenRangefinderGlitchesDropoutsAndStuckOutputThenNavEkfHoldsClearanceAndRawRangeDoesNot) {
  // Given the carton-box flights with spurious returns (4/s), dropouts
  // (1/s x 0.3 s) and a frozen output (0.3/s x 0.2 s) from the rangefinder model.
  ASSERT_TRUE(WithRangefinderFaults(CartonBox().FindVariant("cascade_nav_ekf")->scenario).Validate().empty());
  const FaultFigures nav_clean = FlyWithFaults("cascade_nav_ekf", false);
  const FaultFigures nav = FlyWithFaults("cascade_nav_ekf", true);
  const FaultFigures raw = FlyWithFaults("cascade_raw_range", true);
  std::cout << "faults: nav_ekf min clearance " << nav.min_clearance_m << " m, max tracking error "
            << nav.max_tracking_error_m << " m, worst rms " << nav.max_rms_tracking_error_m
            << " m (no faults: " << nav_clean.min_clearance_m << ", " << nav_clean.max_tracking_error_m << ", "
            << nav_clean.max_rms_tracking_error_m << "); raw_range min clearance " << raw.min_clearance_m
            << " m, max tracking error " << raw.max_tracking_error_m << " m, worst rms " << raw.max_rms_tracking_error_m
            << " m, crashes " << raw.crashes << "\n";
  // Then nav_ekf rejects the faulty samples and flies as it does without
  // faults (worst tracking error within 0.1 m of the fault-free flights,
  // which include the 0.48 m box edges), while raw_range, which takes every
  // valid sample, loses the clearance it is asked to hold.
  EXPECT_EQ(nav.crashes, 0);
  EXPECT_GT(nav.range_rejected, nav_clean.range_rejected + 100 * kFlights);
  EXPECT_LT(nav.max_tracking_error_m, nav_clean.max_tracking_error_m + 0.1);
  EXPECT_GT(nav.min_clearance_m, nav_clean.min_clearance_m - 0.1);
  EXPECT_GT(raw.max_tracking_error_m, 2.0 * nav.max_tracking_error_m);
  EXPECT_GT(raw.max_rms_tracking_error_m, 2.0 * nav.max_rms_tracking_error_m);
}

}  // namespace
}  // namespace ridgeline::campaigns
