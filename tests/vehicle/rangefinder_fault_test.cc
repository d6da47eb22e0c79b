#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/rangefinder.h"

namespace ridgeline::vehicle {
namespace {

world::WorldSpec FlatWorld() {
  world::WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-10.0, 10.0);
  spec.y_range_m = Eigen::Vector2d(-10.0, 10.0);
  return spec;
}

RangefinderConfig Noiseless() {
  RangefinderConfig config;
  config.noise_std_m = 0.0;
  config.resolution_m = 0.0;
  return config;
}

VehicleState At(double height_m, double pitch_rad = 0.0) {
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.3, 0.1, height_m);
  state.attitude = FromEulerAngles(Eigen::Vector3d(0.0, pitch_rad, 0.4));
  return state;
}

TEST(RangefinderConeTest, GivenEightMilliradianConeWhenTiltedThenNearestRayReadsHeightOverCosineOfTiltLessHalfAngle) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config = Noiseless();
  config.beam_ring_rays = 4;  // one ring ray lies in the pitch plane, on the near side
  Rangefinder rangefinder(config, RandomStream(1));
  for (const double tilt : {0.0, 0.2, 0.5, 0.7}) {
    const RangeSample sample = rangefinder.Sample(At(2.0, tilt), map);
    ASSERT_TRUE(sample.valid);
    const double nearest_tilt = std::max(tilt - 0.004, 0.0);
    const double expected = tilt == 0.0 ? 2.0 : 2.0 / std::cos(nearest_tilt);
    EXPECT_NEAR(sample.range_m, expected, 1e-5) << "tilt " << tilt;
    EXPECT_LE(sample.range_m, 2.0 / std::cos(tilt) + 1e-9);
  }
}

TEST(RangefinderConeTest, GivenMountPitchAndLeverArmThenBeamStartsAtTheMountAndTiltsForward) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config = Noiseless();
  config.mount_pitch_deg = 30.0;
  config.mount_position_body_m = {0.1, 0.0, -0.05};
  Rangefinder rangefinder(config, RandomStream(1));
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 2.0);
  const world::Ray ray = rangefinder.BeamRay(state);
  EXPECT_NEAR(ray.direction.x(), 0.5, 1e-12);  // forward component sin 30 deg
  EXPECT_NEAR(ray.origin_m.z(), 1.95, 1e-12);
  const RangeSample sample = rangefinder.Sample(state, map);
  EXPECT_NEAR(sample.range_m, 1.95 / std::cos(std::numbers::pi / 6.0), 1e-5);
}

TEST(RangefinderConeTest, GivenNoiseGrowingWithRangeThenSigmaIsConstantPlusSlopeTimesRange) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config;
  config.resolution_m = 0.0;
  config.noise_std_m = 0.02;
  config.noise_std_per_m = 0.01;
  Rangefinder rangefinder(config, RandomStream(3, 0, "sensors.rangefinder"));
  double square = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) square += std::pow(rangefinder.Sample(At(8.0), map).range_m - 8.0, 2);
  EXPECT_NEAR(std::sqrt(square / n), 0.02 + 0.08, 0.03 * 0.1);
}

TEST(RangefinderReportTest, GivenNoReturnThenReportFollowsTheConfiguredConvention) {
  const world::OccupancyMap map(FlatWorld());
  for (const auto& [mode, valid, range] :
       {std::tuple{"invalid", false, 0.0}, std::tuple{"zero", true, 0.0}, std::tuple{"max", true, 40.0}}) {
    RangefinderConfig config = Noiseless();
    config.out_of_range_report = mode;
    Rangefinder rangefinder(config, RandomStream(1));
    const RangeSample sample = rangefinder.Sample(At(0.02), map);  // below the 5 cm minimum
    EXPECT_EQ(sample.valid, valid) << mode;
    EXPECT_EQ(sample.range_m, range) << mode;
  }
}

TEST(RangefinderReportTest, GivenAliasReportBeyondMaxRangeThenSamplesAlternateZeroAndTheTrueRangeStartingWithZero) {
  world::WorldSpec spec = FlatWorld();
  spec.ceiling_m = 100.0;
  const world::OccupancyMap map(spec);
  RangefinderConfig config = Noiseless();
  config.out_of_range_report = "alias";
  Rangefinder rangefinder(config, RandomStream(1));
  // Ground 45 m below: beyond the 40 m maximum, within the 80 m the unit still sees.
  for (int k = 0; k < 8; ++k) {
    const RangeSample sample = rangefinder.Sample(At(45.0), map);
    EXPECT_TRUE(sample.valid) << k;
    EXPECT_NEAR(sample.range_m, k % 2 == 0 ? 0.0 : 45.0, 1e-5) << "sample " << k;
  }
  // Back in range: the true range, and the next run beyond max starts again with 0.
  EXPECT_NEAR(rangefinder.Sample(At(30.0), map).range_m, 30.0, 1e-5);
  EXPECT_EQ(rangefinder.Sample(At(45.0), map).range_m, 0.0);
  EXPECT_NEAR(rangefinder.Sample(At(45.0), map).range_m, 45.0, 1e-5);
  // No return at all (ground beyond twice the maximum and the search margin) and a too-short return read 0.
  for (const double height : {95.0, 95.0, 95.0, 0.02, 0.02}) {
    const RangeSample sample = rangefinder.Sample(At(height), map);
    EXPECT_TRUE(sample.valid) << height;
    EXPECT_EQ(sample.range_m, 0.0) << height;
  }
}

TEST(RangefinderReportTest, GivenAliasReportWithDropoutsThenADropoutReadsZero) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config = Noiseless();
  config.out_of_range_report = "alias";
  config.dropout.windows_s = {{0.0, 1.0}};
  Rangefinder rangefinder(config, RandomStream(1));
  VehicleState state = At(2.0);
  const RangeSample sample = rangefinder.Sample(state, map);
  EXPECT_TRUE(sample.valid);
  EXPECT_EQ(sample.range_m, 0.0);
  state.time_s = 2.0;
  EXPECT_NEAR(rangefinder.Sample(state, map).range_m, 2.0, 1e-5);
}

/// Flies a long stationary hover at 2 m and counts what each fault did.
struct FaultRun {
  double seconds = 0.0;
  long invalid = 0;
  long far_off = 0;  ///< Readings more than 1 m from the truth.
  Rangefinder::FaultCounts counts;
};

FaultRun RunFaults(const RangefinderConfig& config, double seconds) {
  const world::OccupancyMap map(FlatWorld());
  Rangefinder rangefinder(config, RandomStream(12, 0, "sensors.rangefinder"));
  FaultRun run;
  run.seconds = seconds;
  const auto n = static_cast<long>(seconds * config.rate_hz);
  VehicleState state = At(2.0);
  for (long k = 0; k < n; ++k) {
    state.time_s = static_cast<double>(k) / config.rate_hz;
    const RangeSample sample = rangefinder.Sample(state, map);
    if (!sample.valid) ++run.invalid;
    if (sample.valid && std::abs(sample.range_m - 2.0) > 1.0) ++run.far_off;
  }
  run.counts = rangefinder.fault_counts();
  return run;
}

// 400 s at 400 Hz = 160000 samples; counts are binomial, so each expected
// count E is met within 5 sqrt(E) (a false alarm once in ~3 million runs).
TEST(RangefinderFaultTest, GivenDropoutRateThenMissingSamplesOccurAtThatRate) {
  RangefinderConfig config = Noiseless();
  config.dropout.rate_per_s = 8.0;  // 2 % of samples
  const FaultRun run = RunFaults(config, 400.0);
  const double expected = 8.0 * 400.0;  // one-sample episodes: every sample is an independent trial
  EXPECT_NEAR(static_cast<double>(run.invalid), expected, 5.0 * std::sqrt(expected));
  EXPECT_EQ(run.invalid, run.counts.dropouts);
}

TEST(RangefinderFaultTest, GivenSpuriousRateThenWildReturnsOccurAtThatRate) {
  RangefinderConfig config = Noiseless();
  config.spurious.rate_per_s = 4.0;
  const FaultRun run = RunFaults(config, 400.0);
  const double expected = 4.0 * 400.0;
  EXPECT_NEAR(static_cast<double>(run.counts.spurious), expected, 5.0 * std::sqrt(expected));
  // Uniform over [0.05, 40] m: 2 of 39.95 m lie within 1 m of the truth.
  EXPECT_NEAR(static_cast<double>(run.far_off), expected * (1.0 - 2.0 / 39.95), 5.0 * std::sqrt(expected));
}

TEST(RangefinderFaultTest, GivenNearZeroSpuriousBandThenDrawsStayInTheBandAtTheStatedRateAndSpreadUniformly) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config = Noiseless();
  config.spurious.rate_per_s = 4.0;
  config.spurious_max_m = 0.3;
  Rangefinder rangefinder(config, RandomStream(12, 0, "sensors.rangefinder"));
  const long n = 400 * 400;
  long in_band = 0, lower_half = 0, elsewhere = 0;
  VehicleState state = At(2.0);
  for (long k = 0; k < n; ++k) {
    state.time_s = static_cast<double>(k) / config.rate_hz;
    const RangeSample sample = rangefinder.Sample(state, map);
    ASSERT_TRUE(sample.valid);
    if (std::abs(sample.range_m - 2.0) < 1e-6) continue;
    if (sample.range_m >= 0.05 && sample.range_m <= 0.3) {
      ++in_band;
      if (sample.range_m < 0.175) ++lower_half;
    } else {
      ++elsewhere;
    }
  }
  const double expected = 4.0 * 400.0;
  const long spurious = rangefinder.fault_counts().spurious;
  EXPECT_NEAR(static_cast<double>(spurious), expected, 5.0 * std::sqrt(expected));
  EXPECT_EQ(in_band, spurious);
  EXPECT_EQ(elsewhere, 0);
  // Uniform over [0.05, 0.3] m: half below the middle, binomial within 5 sigma.
  const auto count = static_cast<double>(spurious);
  EXPECT_NEAR(static_cast<double>(lower_half), 0.5 * count, 5.0 * std::sqrt(0.25 * count));
}

TEST(RangefinderFaultTest, GivenSpuriousBandOutsideTheSensorRangeThenValidateNamesIt) {
  RangefinderConfig config;
  for (const double bad : {0.04, 41.0, -1.0}) {
    config.spurious_max_m = bad;
    const FieldErrors errors = config.Validate(1000.0);
    ASSERT_EQ(errors.size(), 1u) << bad;
    EXPECT_EQ(errors[0].path, "spurious_max_m");
  }
  config.spurious_max_m = 0.3;
  EXPECT_TRUE(config.Validate(1000.0).empty());
}

TEST(RangefinderFaultTest, GivenOffsetEpisodesThenOnsetsPerFaultFreeSecondMatchTheRateAndEachLastsItsDuration) {
  RangefinderConfig config = Noiseless();
  config.offset.rate_per_s = 0.1;
  config.offset.duration_s = 0.499;  // 200 samples at 400 Hz
  const FaultRun run = RunFaults(config, 4000.0);
  const double onsets = static_cast<double>(run.counts.offset_onsets);
  const double faulty_seconds = onsets * 0.5;  // 200 samples each
  EXPECT_NEAR(onsets / (run.seconds - faulty_seconds), 0.1, 5.0 * std::sqrt(400.0) / 4000.0);
  // Every faulty sample reads 9 m long: 200 samples per episode.
  EXPECT_NEAR(static_cast<double>(run.far_off), onsets * 200.0, 200.0);  // the last episode may be cut short
}

TEST(RangefinderFaultTest, GivenStuckAtZeroEpisodesThenOutputsAreInvalidForTheirDuration) {
  RangefinderConfig config = Noiseless();
  config.stuck.rate_per_s = 0.2;
  config.stuck.duration_s = 0.0495;  // 20 zero readings at 400 Hz, the drivers' reset count
  config.stuck_at_zero = true;
  const FaultRun run = RunFaults(config, 2000.0);
  const double onsets = static_cast<double>(run.counts.stuck_onsets);
  const double expected = 0.2 * 2000.0;
  EXPECT_NEAR(onsets, expected, 5.0 * std::sqrt(expected));
  EXPECT_NEAR(static_cast<double>(run.invalid), onsets * 20.0, 20.0);
}

TEST(RangefinderFaultTest, GivenStuckScheduleThenTheLastValueIsHeldInsideTheWindow) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config = Noiseless();
  config.stuck.windows_s = {{1.0, 2.0}};
  Rangefinder rangefinder(config, RandomStream(1));
  for (int k = 0; k < 1200; ++k) {
    VehicleState state = At(2.0 + 0.001 * k);  // climbing 0.4 m/s at 400 Hz
    state.time_s = k / 400.0;
    const RangeSample sample = rangefinder.Sample(state, map);
    const double held = 2.0 + 0.001 * 399;  // last reading before t = 1 s
    if (state.time_s >= 1.0 && state.time_s <= 2.0) {
      EXPECT_NEAR(sample.range_m, held, 1e-5) << state.time_s;
    } else {
      EXPECT_NEAR(sample.range_m, 2.0 + 0.001 * k, 1e-5) << state.time_s;
    }
  }
}

TEST(RangefinderFaultTest, GivenBadFaultParametersThenValidateNamesTheNestedPath) {
  RangefinderConfig config;
  config.dropout.rate_per_s = -1.0;
  config.offset.windows_s = {{2.0, 1.0}};
  config.out_of_range_report = "nan";
  config.beam_ring_rays = 40;
  const FieldErrors errors = config.Validate(1000.0);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].path, "beam_ring_rays");
  EXPECT_EQ(errors[1].path, "out_of_range_report");
  EXPECT_EQ(errors[2].path, "dropout/rate_per_s");
  EXPECT_EQ(errors[3].path, "offset/windows_s/0/1");
}

}  // namespace
}  // namespace ridgeline::vehicle
