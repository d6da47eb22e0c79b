#include "results/flight_metrics.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ridgeline::results
