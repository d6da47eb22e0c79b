#include "vehicle/barometer.h"
#include "vehicle/magnetometer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ridgeline::vehicle {
namespace {

TEST(BarometerTest, GivenGroundEffectBandThenErrorRampsFromTouchdownValueToZeroAtBandTop) {
  BarometerConfig config;
  config.noise_std_m = 0.0;
  config.ground_effect_height_m = 0.5;
  config.ground_effect_error_m = -0.4;
  Barometer barometer(config, RandomStream(1));
  VehicleState state;
  state.position_m.z() = 10.0;
  EXPECT_NEAR(barometer.Sample(state, 0.0).altitude_m, 9.6, 1e-12);
  EXPECT_NEAR(barometer.Sample(state, 0.25).altitude_m, 9.8, 1e-12);
  EXPECT_NEAR(barometer.Sample(state, 0.5).altitude_m, 10.0, 1e-12);
  EXPECT_NEAR(barometer.Sample(state, 3.0).altitude_m, 10.0, 1e-12);
}

TEST(BarometerTest, GivenDriftThenReadingsWanderWithTheConfiguredSpreadAndCorrelation) {
  BarometerConfig config;
  config.noise_std_m = 0.0;
  config.drift_std_m = 0.5;
  config.drift_time_constant_s = 10.0;
  double square = 0.0, lag = 0.0;
  const int flights = 2000;
  for (int flight = 0; flight < flights; ++flight) {
    Barometer barometer(config, RandomStream(3, static_cast<std::uint64_t>(flight), "sensors.barometer"));
    VehicleState state;
    const double first = barometer.Sample(state).altitude_m;
    for (int k = 0; k < 499; ++k) barometer.Sample(state);  // 10 s at 50 Hz
    const double later = barometer.Sample(state).altitude_m;
    square += first * first;
    lag += first * later;
  }
  EXPECT_NEAR(std::sqrt(square / flights), 0.5, 0.04 * 0.5);
  EXPECT_NEAR(lag / square, std::exp(-1.0), 0.05);  // autocorrelation at one time constant
}

TEST(BarometerTest, GivenNegativeNoiseThenValidateRefusesIt) {
  BarometerConfig config;
  config.noise_std_m = -0.1;
  config.rate_hz = 5000.0;
  const FieldErrors errors = config.Validate(1000.0);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].path, "rate_hz");
  EXPECT_EQ(errors[1].path, "noise_std_m");
}

TEST(MagnetometerTest, GivenYawedVehicleThenBodyFieldIsWorldFieldRotatedBackPlusOffset) {
  MagnetometerConfig config;
  config.noise_density_gauss_sqrt_hz = 0.0;
  config.earth_field_world_gauss = {0.0, 0.2, -0.4};
  config.hard_iron_offset_body_gauss = {0.01, 0.0, 0.0};
  Magnetometer magnetometer(config, RandomStream(1));
  VehicleState state;
  state.attitude = FromEulerAngles(Eigen::Vector3d(0.0, 0.0, std::acos(-1.0) / 2.0));  // nose north
  const MagnetometerSample sample = magnetometer.Sample(state);
  // Nose north: body x is world north, body y is world west.
  EXPECT_NEAR(sample.field_body_gauss.x(), 0.2 + 0.01, 1e-12);
  EXPECT_NEAR(sample.field_body_gauss.y(), 0.0, 1e-12);
  EXPECT_NEAR(sample.field_body_gauss.z(), -0.4, 1e-12);
}

TEST(MagnetometerTest, GivenNoiseDensityThenPerSampleSigmaIsDensityTimesRootRate) {
  const MagnetometerConfig config;
  Magnetometer magnetometer(config, RandomStream(2, 0, "sensors.magnetometer"));
  const VehicleState state;
  const Eigen::Vector3d truth(0.0, 0.195, -0.438);
  double square = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) square += (magnetometer.Sample(state).field_body_gauss - truth).squaredNorm();
  EXPECT_NEAR(std::sqrt(square / (3.0 * n)), 4e-4 * 10.0, 0.02 * 4e-3);
}

}  // namespace
}  // namespace ridgeline::vehicle
