#include "gnc/paper_vertical_velocity_ekf.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/random_stream.h"

namespace ridgeline::gnc {
namespace {

vehicle::ImuSample LevelImu(double time_s, double vertical_acceleration) {
  vehicle::ImuSample imu;
  imu.time_s = time_s;
  imu.specific_force_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.81 + vertical_acceleration);
  return imu;
}

TEST(PaperEkfTest, GivenBiasedStartWhenClimbingSteadilyThenRangeDifferentialsCorrectTheVelocity) {
  PaperEkfConfig config;
  config.velocity_process_noise_m_s2_sqrt_hz = 0.5;  // a fast filter for the test
  PaperVerticalVelocityEkf ekf(config, 9.81);
  ekf.Reset(0.3);  // true velocity is 0.1 m/s
  RandomStream noise(5, 0, "range");
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 0.001;
    ekf.Predict(LevelImu(t, 0.0), 0.001);
    if (k % 5 == 0) {
      vehicle::RangeSample range{t, true, 1.0 + 0.1 * t + noise.Normal(0.0, 0.025)};
      ekf.FuseRange(range, 1.0);
    }
  }
  EXPECT_NEAR(ekf.estimate().vertical_velocity_m_s, 0.1, 0.05);
  EXPECT_EQ(ekf.range_status().rejected_count, 0);
}

TEST(PaperEkfTest, GivenBoxEdgeStepInRangeThenDifferentialIsRejectedAndVelocityIsNotKicked) {
  PaperVerticalVelocityEkf ekf(PaperEkfConfig{}, 9.81);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.0025;
    ekf.Predict(LevelImu(t, 0.0), 0.0025);
    const double range = k < 1000 ? 1.9 : 1.42;  // a 0.48 m box appears under the sensor
    ekf.FuseRange(vehicle::RangeSample{t, true, range}, 1.0);
  }
  EXPECT_EQ(ekf.range_status().rejected_count, 1);
  EXPECT_LT(std::abs(ekf.estimate().vertical_velocity_m_s), 1e-9);
  EXPECT_DOUBLE_EQ(ekf.estimate().height_above_ground_m, 1.42);
}

TEST(PaperEkfTest, PredictionIntegratesTheAccelerometerExactly) {
  PaperVerticalVelocityEkf ekf(PaperEkfConfig{}, 9.81);
  for (int k = 0; k < 1000; ++k) ekf.Predict(LevelImu(k * 0.001, 0.7), 0.001);
  EXPECT_NEAR(ekf.estimate().vertical_velocity_m_s, 0.7, 1e-12);
}

}  // namespace
}  // namespace ridgeline::gnc

namespace ridgeline::gnc {
namespace {

TEST(PaperEkfAidSourcesTest, GivenSteadyClimbWhenOnlyBaroAndGnssIncrementsThenVelocityConverges) {
  PaperEkfConfig config;
  config.use_barometer = true;
  config.use_gnss = true;
  config.initial_velocity_std_m_s = 2.0;  // the start is unknown to the filter
  PaperVerticalVelocityEkf filter(config, 9.81);
  filter.Reset(0.0);
  vehicle::ImuSample imu;
  imu.specific_force_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.81);  // climbing at constant 1 m/s
  for (int k = 1; k <= 20000; ++k) {
    const double t = k * 1e-3;
    filter.Predict(imu, 1e-3);
    if (k % 20 == 0) {
      vehicle::BarometerSample baro;
      baro.time_s = t;
      baro.altitude_m = 1.0 * t;
      filter.FuseBarometer(baro);
    }
  }
  EXPECT_NEAR(filter.estimate().vertical_velocity_m_s, 1.0, 0.05);
  EXPECT_GT(filter.status().barometer.fused_count, 900);
  vehicle::GnssSample gnss;
  gnss.valid = true;
  gnss.velocity_m_s = Eigen::Vector3d(0.0, 0.0, 1.0);
  gnss.speed_accuracy_m_s = 0.001;
  filter.FuseGnss(gnss);
  EXPECT_NEAR(filter.estimate().vertical_velocity_m_s, 1.0, 0.002);
  EXPECT_EQ(filter.status().gnss.fused_count, 1);
}

TEST(PaperEkfAidSourcesTest, GivenDefaultConfigThenGnssIsNotFused) {
  PaperVerticalVelocityEkf filter(PaperEkfConfig{}, 9.81);
  vehicle::GnssSample gnss;
  gnss.valid = true;
  gnss.velocity_m_s = Eigen::Vector3d(0.0, 0.0, 1.0);
  filter.FuseGnss(gnss);
  EXPECT_EQ(filter.status().gnss.fused_count, 0);
  EXPECT_DOUBLE_EQ(filter.estimate().vertical_velocity_m_s, 0.0);
}

}  // namespace
}  // namespace ridgeline::gnc
