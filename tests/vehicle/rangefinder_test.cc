#include "vehicle/rangefinder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ridgeline::vehicle {
namespace {

world::WorldSpec FlatWorld() {
  world::WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-10.0, 10.0);
  spec.y_range_m = Eigen::Vector2d(-10.0, 10.0);
  return spec;
}

TEST(RangefinderTest, GivenFlatGroundWhenTiltedThenReadsHeightOverCosine) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config;
  config.noise_std_m = 0.0;
  config.resolution_m = 0.0;
  Rangefinder rangefinder(config, RandomStream(1));
  for (const double tilt : {0.0, 0.2, 0.5, 0.7}) {
    VehicleState state;
    state.position_m = Eigen::Vector3d(0.3, 0.1, 2.0);
    state.attitude = FromEulerAngles(Eigen::Vector3d(0.0, tilt, 0.4));
    const RangeSample sample = rangefinder.Sample(state, map);
    ASSERT_TRUE(sample.valid);
    EXPECT_NEAR(sample.range_m, 2.0 / std::cos(tilt), 1e-5) << "tilt " << tilt;
  }
}

TEST(RangefinderTest, GivenDefaultNoiseThenReadingsAreCentimetreQuantisedWithDatasheetSigma) {
  const world::OccupancyMap map(FlatWorld());
  Rangefinder rangefinder(RangefinderConfig{}, RandomStream(7, 0, "sensors.rangefinder"));
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 1.9);
  const int n = 20000;
  double sum = 0.0, square = 0.0;
  for (int i = 0; i < n; ++i) {
    const RangeSample sample = rangefinder.Sample(state, map);
    ASSERT_TRUE(sample.valid);
    ASSERT_NEAR(sample.range_m * 100.0, std::round(sample.range_m * 100.0), 1e-6);
    sum += sample.range_m;
    square += (sample.range_m - 1.9) * (sample.range_m - 1.9);
  }
  EXPECT_NEAR(sum / n, 1.9, 0.001);
  // sigma^2 + q^2/12 with q = 1 cm: sqrt(0.025^2 + 0.01^2/12) = 0.02517 m.
  EXPECT_NEAR(std::sqrt(square / n), 0.02517, 0.0006);
}

TEST(RangefinderTest, GivenGroundBeyondMaxRangeThenSampleIsInvalid) {
  const world::OccupancyMap map(FlatWorld());
  RangefinderConfig config;
  config.max_range_m = 3.0;
  Rangefinder rangefinder(config, RandomStream(3));
  VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 8.0);
  EXPECT_FALSE(rangefinder.Sample(state, map).valid);
}

TEST(RangefinderTest, SampleClockDeliversFourHundredSamplesPerSecondAtOneKilohertz) {
  Rangefinder rangefinder(RangefinderConfig{}, RandomStream(3));
  int samples = 0;
  for (int k = 0; k < 1000; ++k) samples += rangefinder.Due(k * 0.001) ? 1 : 0;
  EXPECT_EQ(samples, 400);
}

TEST(RangefinderTest, RefusesRateAbovePhysicsRate) {
  RangefinderConfig config;
  config.rate_hz = 2000.0;
  const FieldErrors errors = config.Validate(1000.0);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "rate_hz");
}

}  // namespace
}  // namespace ridgeline::vehicle
