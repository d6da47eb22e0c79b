#include "results/flight_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ridgeline::results {
namespace {

/// A trace at 1 kHz over flat ground with a terrain step of `step` at
/// `step_time`, after which the clearance recovers exponentially with time
/// constant `tau`: c(t) = set - step exp(-(t - step_time) / tau).
FlightTrace ExponentialRecovery(double set, double step, double step_time, double tau, double duration) {
  FlightTrace trace;
  for (int k = 0; k * 0.001 <= duration + 1e-12; ++k) {
    TraceSample sample;
    sample.time_s = k * 0.001;
    const bool after = sample.time_s >= step_time - 1e-12;
    sample.terrain_height_m = after ? step : 0.0;
    sample.clearance_m = after ? set - step * std::exp(-(sample.time_s - step_time) / tau) : set;
    sample.position_m = {0.5 * sample.time_s, 0.0, sample.terrain_height_m + sample.clearance_m};
    trace.push_back(sample);
  }
  return trace;
}

TEST(FlightMetricsTest, GivenExponentialRecoveryThenAdjustmentTimeIsTauLogStepOverBand) {
  FlightMetricsConfig config;  // band 0.05 m, hold 0.5 s
  const FlightTrace trace = ExponentialRecovery(1.9, 0.48, 2.0, 0.3, 6.0);
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, config);
  ASSERT_EQ(metrics.events.size(), 1u);
  const TerrainStepEvent& event = metrics.events[0];
  EXPECT_EQ(event.kind, "step_up");
  EXPECT_NEAR(event.time_s, 2.0, 1e-9);
  EXPECT_NEAR(event.step_m, 0.48, 1e-12);
  ASSERT_TRUE(event.settled);
  // 0.48 exp(-t/0.3) = 0.05  ->  t = 0.3 ln(9.6) = 0.6786 s, to the next 1 ms sample.
  EXPECT_NEAR(*event.adjustment_time_s, 0.3 * std::log(0.48 / 0.05), 1e-3);
  EXPECT_NEAR(event.overshoot_m, 0.0, 1e-12);
  EXPECT_NEAR(metrics.min_clearance_m, 1.9 - 0.48, 1e-12);
}

TEST(FlightMetricsTest, GivenNextStepBeforeSettlingThenEventIsUnsettledNotDropped) {
  FlightTrace trace = ExponentialRecovery(1.9, 0.48, 2.0, 2.0, 4.0);
  // A step down 0.8 s after the step up: clearance was 1.9 - 0.48 e^-0.4 = 1.578.
  for (TraceSample& sample : trace) {
    if (sample.time_s >= 2.8 - 1e-12) {
      sample.terrain_height_m = 0.0;
      sample.clearance_m = 1.9;
    }
  }
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 2u);
  EXPECT_EQ(metrics.events[0].kind, "step_up");
  EXPECT_FALSE(metrics.events[0].settled);
  EXPECT_FALSE(metrics.events[0].adjustment_time_s.has_value());
  EXPECT_EQ(metrics.events[1].kind, "step_down");
  EXPECT_TRUE(metrics.events[1].settled);
  EXPECT_NEAR(*metrics.events[1].adjustment_time_s, 0.0, 1e-9);
}

TEST(FlightMetricsTest, GivenOvershootingRecoveryThenOvershootIsThePeakPastTheSetClearance) {
  FlightTrace trace = ExponentialRecovery(1.9, 0.48, 1.0, 0.2, 4.0);
  for (TraceSample& sample : trace) {
    // Add a bump of 7 cm centred at t = 1.6 s.
    sample.clearance_m += 0.07 * std::exp(-std::pow((sample.time_s - 1.6) / 0.05, 2));
  }
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 1u);
  const double expected = 0.07 - 0.48 * std::exp(-0.6 / 0.2);  // at the bump's peak
  EXPECT_NEAR(metrics.events[0].overshoot_m, expected, 2e-3);
  // The bump peaks at +0.046 m, inside the 0.05 m band, so settling is unaffected.
  EXPECT_NEAR(*metrics.events[0].adjustment_time_s, 0.2 * std::log(0.48 / 0.05), 1e-3);
}

TEST(FlightMetricsTest, GivenExponentialRecoveryThenRiseTimeIsTauLogNine) {
  // e(t) = -step exp(-t / tau): 10% recovered at tau ln(1/0.9), 90% at tau ln 10.
  const FlightTrace trace = ExponentialRecovery(1.9, 0.48, 2.0, 0.3, 6.0);
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 1u);
  ASSERT_TRUE(metrics.events[0].rise_time_s.has_value());
  EXPECT_NEAR(*metrics.events[0].rise_time_s, 0.3 * std::log(9.0), 2e-3);  // 0.659 s, to 1 ms samples
}

TEST(FlightMetricsTest, GivenAnEventCutShortThenItHasNoRiseTime) {
  // tau = 2 s, next event after 0.8 s: only 1 - e^-0.4 = 33% recovered.
  FlightTrace trace = ExponentialRecovery(1.9, 0.48, 2.0, 2.0, 4.0);
  for (TraceSample& sample : trace) {
    if (sample.time_s >= 2.8 - 1e-12) {
      sample.terrain_height_m = 0.0;
      sample.clearance_m = 1.9;
    }
  }
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 2u);
  EXPECT_FALSE(metrics.events[0].rise_time_s.has_value());
  EXPECT_FALSE(metrics.events[1].rise_time_s.has_value());  // no error to recover from
}

TEST(FlightMetricsTest, GivenADescentIntoTheGroundThenFloorTimeMinimumAndErrorsAreKnown) {
  // Given a vehicle at the set clearance 1.9 m for 1 s that then sinks at 1 m/s into
  // flat ground (a crash at t = 2.9 s), when the metrics are computed with a 1 m floor,
  // then it spent 1.0 s below the floor (t = 1.9 .. 2.9 s) and its minimum clearance is 0.
  FlightTrace trace;
  for (int k = 0; k <= 2900; ++k) {
    TraceSample sample;
    sample.time_s = k * 0.001;
    sample.clearance_m = sample.time_s <= 1.0 ? 1.9 : 1.9 - (sample.time_s - 1.0);
    sample.position_m = {0.5 * sample.time_s, 0.0, sample.clearance_m};
    sample.clearance_3d_m = std::max(0.0, sample.clearance_m - 0.06);  // a box 6 cm below the centre
    trace.push_back(sample);
  }
  FlightMetricsConfig config;
  config.floor_clearance_m = 1.0;
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, config);
  EXPECT_TRUE(metrics.events.empty());
  EXPECT_NEAR(metrics.min_clearance_m, 0.0, 1e-9);
  EXPECT_NEAR(metrics.time_below_floor_s, 1.0, 1.5e-3);
  EXPECT_NEAR(metrics.max_tracking_error_m, 1.9, 1e-9);
  EXPECT_EQ(metrics.min_clearance_3d_m, 0.0);
  // |error| is 0 for 1001 samples, then 0.001, 0.002, ... 1.9 m (1900 samples): the
  // 95th percentile (type 7, h = 0.95 * 2900 = 2755) is sorted[2755] = 1.755 m.
  EXPECT_NEAR(metrics.p95_tracking_error_m, 1.755, 1e-9);
}

/// A trace at 1 kHz flown along x at `speed` over the terrain profile
/// `terrain(x)`, at the set clearance `set` above it plus `offset(t)`.
template <class Terrain, class Offset>
FlightTrace AlongProfile(double set, double speed, double duration, Terrain terrain, Offset offset) {
  FlightTrace trace;
  for (int k = 0; k * 0.001 <= duration + 1e-12; ++k) {
    TraceSample sample;
    sample.time_s = k * 0.001;
    const double x = speed * sample.time_s;
    sample.terrain_height_m = terrain(x);
    sample.clearance_m = set + offset(sample.time_s);
    sample.position_m = {x, 0.0, sample.terrain_height_m + sample.clearance_m};
    trace.push_back(sample);
  }
  return trace;
}

TEST(FlightMetricsTest, GivenACliffSpreadOverOneGridCellThenItIsOneStepOfTheFullHeight) {
  // Given a heightfield cliff: 0.48 m rising linearly over the 0.1 m cell x = 1.0 .. 1.1,
  // crossed at 0.5 m/s (2.4 mm per 1 ms sample, far below the 0.1 m threshold per sample),
  // then the change within 0.25 m of track passes 0.1 m at x = 1.0 + 0.1 * 0.1 / 0.48,
  // and the event's step is the whole 0.48 m.
  const auto cliff = [](double x) { return 0.48 * std::clamp((x - 1.0) / 0.1, 0.0, 1.0); };
  const FlightTrace trace = AlongProfile(1.9, 0.5, 6.0, cliff, [](double) { return 0.0; });
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 1u);
  EXPECT_EQ(metrics.events[0].kind, "step_up");
  EXPECT_NEAR(metrics.events[0].step_m, 0.48, 1e-9);
  const double expected_x = 1.0 + 0.1 * 0.1 / 0.48;
  EXPECT_NEAR(metrics.events[0].x_m, expected_x, 0.5e-3 + 1e-9);  // to the next 0.5 mm sample
  EXPECT_NEAR(metrics.events[0].time_s, expected_x / 0.5, 1e-3 + 1e-9);
}

TEST(FlightMetricsTest, GivenAWallNarrowerThanTheStepDistanceThenItsTwoEdgesAreTwoEvents) {
  // A 0.1 m thick, 0.48 m high wall at x = 1.0: up at 1.0, down at 1.1, exactly.
  const auto wall = [](double x) { return x >= 1.0 - 1e-12 && x < 1.1 - 1e-12 ? 0.48 : 0.0; };
  const FlightTrace trace = AlongProfile(1.9, 0.5, 6.0, wall, [](double) { return 0.0; });
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 2u);
  EXPECT_EQ(metrics.events[0].kind, "step_up");
  EXPECT_NEAR(metrics.events[0].time_s, 2.0, 1e-9);
  EXPECT_NEAR(metrics.events[0].step_m, 0.48, 1e-12);
  EXPECT_EQ(metrics.events[1].kind, "step_down");
  EXPECT_NEAR(metrics.events[1].time_s, 2.2, 1e-9);
  EXPECT_NEAR(metrics.events[1].step_m, -0.48, 1e-12);
}

TEST(FlightMetricsTest, GivenASlopeBelowThresholdOverStepDistanceThenNoEventButABoxOnItIsOne) {
  // Grade 0.3 rises 0.075 m within 0.25 m: no step. A 0.2 m box edge at x = 3 on it is one,
  // measured with the slope's rise over the event.
  const auto slope = [](double x) { return 0.3 * x; };
  const FlightMetrics plain =
      ComputeFlightMetrics(AlongProfile(1.9, 0.5, 10.0, slope, [](double) { return 0.0; }), 1.9, FlightMetricsConfig{});
  EXPECT_TRUE(plain.events.empty());
  const auto box = [](double x) { return 0.3 * x + (x >= 3.0 - 1e-12 ? 0.2 : 0.0); };
  const FlightMetrics boxed =
      ComputeFlightMetrics(AlongProfile(1.9, 0.5, 10.0, box, [](double) { return 0.0; }), 1.9, FlightMetricsConfig{});
  ASSERT_EQ(boxed.events.size(), 1u);
  EXPECT_NEAR(boxed.events[0].time_s, 6.0, 1e-9);
  EXPECT_GT(boxed.events[0].step_m, 0.2);
  EXPECT_LT(boxed.events[0].step_m, 0.2 + 0.3 * 0.51);
}

TEST(FlightMetricsTest, GivenAnExcursionAfterAFirstHoldInTheBandThenTheEventSettlesAfterIt) {
  // Given an event whose clearance is in the band from the start, holds 0.6 s, then
  // overshoots by 0.22 m around t = 3.0 s and is back in the band at t = 3.2 s, when the
  // metrics are computed, then the event settles at its last entry into the band
  // (1.2 s after it), never "settled, adjustment 0 s" with a 0.22 m overshoot.
  FlightTrace trace = ExponentialRecovery(1.9, 0.48, 2.0, 0.3, 8.0);
  for (TraceSample& sample : trace) {
    sample.clearance_m = 1.9;
    if (sample.time_s >= 2.0 - 1e-12) sample.terrain_height_m = 0.48;
    if (sample.time_s > 2.8 && sample.time_s < 3.2) sample.clearance_m = 1.9 + 0.22;
    sample.position_m[2] = sample.terrain_height_m + sample.clearance_m;
  }
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 1u);
  EXPECT_NEAR(metrics.events[0].overshoot_m, 0.22, 1e-12);
  ASSERT_TRUE(metrics.events[0].settled);
  EXPECT_NEAR(*metrics.events[0].adjustment_time_s, 1.2, 1.5e-3);
}

TEST(FlightMetricsTest, GivenAnExcursionTooCloseToTheEndThenTheEventIsUnsettled) {
  // Back in the band only 0.3 s before the end of the flight: the 0.5 s hold cannot be shown.
  FlightTrace trace = ExponentialRecovery(1.9, 0.48, 2.0, 0.3, 4.0);
  for (TraceSample& sample : trace) {
    sample.clearance_m = sample.time_s > 3.5 && sample.time_s < 3.7 ? 1.9 - 0.1 : 1.9;
  }
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  ASSERT_EQ(metrics.events.size(), 1u);
  EXPECT_FALSE(metrics.events[0].settled);
  EXPECT_FALSE(metrics.events[0].adjustment_time_s.has_value());
}

TEST(FlightMetricsTest, GivenATraceEndingInContactThenClearanceMetricsIncludeTheContact) {
  // Given a flight at 1.9 m clearance whose box touched a wall at its last sample (the ray
  // straight down still reads 1.9 m), when its metrics count the contact, then both
  // minimum clearances are 0 and the contact step is time below the floor.
  FlightTrace trace = AlongProfile(
      1.9, 0.5, 3.0, [](double) { return 0.0; }, [](double) { return 0.0; });
  for (TraceSample& sample : trace) sample.clearance_3d_m = sample.time_s > 2.5 ? 0.3 : std::nan("");
  const FlightMetrics flown = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{}, TraceEnd::kFlown);
  EXPECT_NEAR(flown.min_clearance_m, 1.9, 1e-12);
  EXPECT_NEAR(flown.min_clearance_3d_m, 0.3, 1e-12);
  const FlightMetrics crashed = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{}, TraceEnd::kContact);
  EXPECT_EQ(crashed.min_clearance_m, 0.0);
  EXPECT_EQ(crashed.min_clearance_3d_m, 0.0);
  EXPECT_NEAR(crashed.time_below_floor_s, 0.001, 1e-9);
  EXPECT_NEAR(crashed.max_tracking_error_m, 1.9, 1e-12);
}

TEST(FlightMetricsTest, HeightEstimateErrorCountsFromTheFirstValidRange) {
  FlightTrace trace = ExponentialRecovery(1.9, 0.48, 2.0, 0.3, 4.0);
  for (TraceSample& sample : trace) {
    sample.range_valid = sample.time_s >= 0.5;
    // Before the first range the estimate is meaningless (here 0); after it reads 10 cm high.
    sample.height_estimate_m = sample.range_valid ? sample.clearance_m + 0.1 : 0.0;
  }
  const FlightMetrics metrics = ComputeFlightMetrics(trace, 1.9, FlightMetricsConfig{});
  EXPECT_NEAR(metrics.height_estimate_error_rms_m, 0.1, 1e-12);
  EXPECT_NEAR(metrics.height_estimate_error_max_m, 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(metrics.min_clearance_3d_m));  // the trace carries no 3D clearance
}

}  // namespace
}  // namespace ridgeline::results
