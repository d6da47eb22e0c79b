#include "vehicle/imu.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support/allan_deviation.h"

namespace ridgeline::vehicle {
namespace {

/// PX4 SITL (iris model) IMU figures, bias as a pure random walk so
/// that the Allan deviation has the textbook form N / sqrt(tau) + K sqrt(tau / 3).
ImuConfig AllanConfig() {
  ImuConfig config;
  config.gyro_noise_density_rad_s_sqrt_hz = 1.8665e-4;
  config.gyro_bias_random_walk_rad_s2_sqrt_hz = 3.8785e-5;
  config.gyro_bias_correlation_time_s = 0.0;
  config.accel_noise_density_m_s2_sqrt_hz = 1.86e-3;
  config.accel_bias_random_walk_m_s3_sqrt_hz = 6.0e-3;
  config.accel_bias_correlation_time_s = 0.0;
  config.gyro_resolution_rad_s = 0.0;
  config.accel_resolution_m_s2 = 0.0;
  return config;
}

struct StationaryRecord {
  std::array<std::vector<double>, 3> gyro;
  std::array<std::vector<double>, 3> accel;
};

StationaryRecord RecordStationary(const ImuConfig& config, double duration_s, std::uint64_t seed) {
  Imu imu(config, RandomStream(seed, 0, "sensors.imu"));
  const auto n = static_cast<std::size_t>(duration_s * config.rate_hz);
  StationaryRecord record;
  for (int axis = 0; axis < 3; ++axis) {
    record.gyro[axis].reserve(n);
    record.accel[axis].reserve(n);
  }
  const Eigen::Vector3d rest_force(0.0, 0.0, 9.81);
  for (std::size_t k = 0; k < n; ++k) {
    const ImuSample sample = imu.Measure(static_cast<double>(k) / config.rate_hz, Eigen::Vector3d::Zero(), rest_force);
    for (int axis = 0; axis < 3; ++axis) {
      record.gyro[axis].push_back(sample.angular_velocity_rad_s[axis]);
      record.accel[axis].push_back(sample.specific_force_m_s2[axis] - rest_force[axis]);
    }
  }
  return record;
}

/// Fits N and K per axis over tau in [tau_min, record / 10] and averages the three axes.
AllanFit FitAxes(const std::array<std::vector<double>, 3>& axes, double period_s, double tau_min_s) {
  AllanFit mean;
  for (const std::vector<double>& signal : axes) {
    const std::vector<AllanPoint> points = OverlappingAllanDeviation(signal, period_s);
    const AllanFit fit = FitWhiteNoiseAndRandomWalk(points, tau_min_s, 1e9);
    mean.noise_density += fit.noise_density / 3.0;
    mean.bias_random_walk += fit.bias_random_walk / 3.0;
  }
  return mean;
}

TEST(AllanDeviationTest, GivenWhiteNoiseOfKnownDensityThenDeviationIsDensityOverRootTau) {
  // Independent truth: for white noise of sigma per sample at rate f, the
  // density is sigma / sqrt(f) and sigma(tau) = N / sqrt(tau) exactly in expectation.
  RandomStream stream(3);
  const double rate = 100.0, sigma = 0.5;
  std::vector<double> signal(200000);
  for (double& value : signal) value = stream.Normal(0.0, sigma);
  const std::vector<AllanPoint> points = OverlappingAllanDeviation(signal, 1.0 / rate);
  ASSERT_GT(points.size(), 30u);
  const double density = sigma / std::sqrt(rate);
  for (const AllanPoint& point : points) {
    if (point.tau_s > 20.0) break;  // >= 100 clusters: sampling error under ~7 %
    EXPECT_NEAR(point.deviation, density / std::sqrt(point.tau_s), 0.1 * density / std::sqrt(point.tau_s))
        << "tau " << point.tau_s;
  }
}

// The random-walk branch on a synthetic walk, independent of the IMU: a rate
// b_k = b_{k-1} + K sqrt(tau_0) w_k (w standard normal) has the Allan
// deviation K sqrt(tau / 3) for tau >> tau_0 (IEEE Std 952, Annex C; the
// discrete walk adds K^2 tau_0^2 / (6 tau), under 0.1 % here). 10^6 samples
// at 100 Hz: from tau = 1 s to 100 s (>= 100 clusters) every point within
// 15 % (the overlapping estimator's sampling error at 100 clusters is about
// 7 % for a walk), and the fit recovers K within 10 % and N near zero.
// Catches a walk term of tau / 2 or tau, or a wrong cluster count, that an
// error shared with the IMU's own walk would hide.
TEST(AllanDeviationTest, GivenSyntheticRandomWalkThenDeviationIsWalkTimesRootTauOverThree) {
  RandomStream stream(5);
  const double rate = 100.0, walk = 2.0e-3;
  std::vector<double> signal(1000000);
  double bias = 0.0;
  for (double& value : signal) {
    bias += walk * std::sqrt(1.0 / rate) * stream.Normal();
    value = bias;
  }
  const std::vector<AllanPoint> points = OverlappingAllanDeviation(signal, 1.0 / rate);
  int checked = 0;
  for (const AllanPoint& point : points) {
    if (point.tau_s < 1.0 || point.tau_s > 100.0) continue;
    const double expected = walk * std::sqrt(point.tau_s / 3.0);
    EXPECT_NEAR(point.deviation, expected, 0.15 * expected) << "tau " << point.tau_s;
    ++checked;
  }
  EXPECT_GE(checked, 20);
  const AllanFit fit = FitWhiteNoiseAndRandomWalk(points, 1.0, 100.0);
  EXPECT_NEAR(fit.bias_random_walk, walk, 0.1 * walk);
  EXPECT_LT(fit.noise_density, 0.1 * walk);
}

void ExpectAllanRecovers(const ImuConfig& config, double duration_s, std::uint64_t seed) {
  const StationaryRecord record = RecordStationary(config, duration_s, seed);
  const double period = 1.0 / config.rate_hz;
  const AllanFit gyro = FitAxes(record.gyro, period, 0.01);
  const AllanFit accel = FitAxes(record.accel, period, 0.01);
  EXPECT_NEAR(gyro.noise_density, config.gyro_noise_density_rad_s_sqrt_hz,
              0.1 * config.gyro_noise_density_rad_s_sqrt_hz);
  EXPECT_NEAR(gyro.bias_random_walk, config.gyro_bias_random_walk_rad_s2_sqrt_hz,
              0.1 * config.gyro_bias_random_walk_rad_s2_sqrt_hz);
  EXPECT_NEAR(accel.noise_density, config.accel_noise_density_m_s2_sqrt_hz,
              0.1 * config.accel_noise_density_m_s2_sqrt_hz);
  EXPECT_NEAR(accel.bias_random_walk, config.accel_bias_random_walk_m_s3_sqrt_hz,
              0.1 * config.accel_bias_random_walk_m_s3_sqrt_hz);
}

// What limits the test is the record length in units of the white/walk
// crossover tau_c = sqrt(3) N / K: the accelerometer's PX4 figures cross at
// 0.54 s, the gyro's at 8.3 s. A 600 s record (0.7 s to run) is 1100 tau_c
// for the accelerometer: over seeds 1..20 the worst errors were 0.4 % (N) and
// 4.4 % (K). For the gyro it is only 72 tau_c (worst K error 15 %), so this
// test gives the gyro the PX4 noise density with a bias walk of 6e-4
// (crossover 0.54 s, worst K error 5.1 % over 20 seeds); the PX4 gyro walk
// itself is checked on a 7200 s record by the long test below.
TEST(ImuTest, GivenStationaryImuWhenComputingAllanDeviationThenNoiseDensityAndBiasWalkAreRecovered) {
  ImuConfig config = AllanConfig();
  config.gyro_bias_random_walk_rad_s2_sqrt_hz = 6.0e-4;
  ExpectAllanRecovers(config, 600.0, 11);
}

TEST(ImuTest, GivenLongRecordThenPx4GyroBiasWalkIsRecovered) { ExpectAllanRecovers(AllanConfig(), 7200.0, 11); }

TEST(ImuTest, GivenScaleFactorSaturationAndQuantisationThenOutputFollowsTheMeasurementModel) {
  ImuConfig config;
  config.gyro_noise_density_rad_s_sqrt_hz = 0.0;
  config.accel_noise_density_m_s2_sqrt_hz = 0.0;
  config.gyro_bias_random_walk_rad_s2_sqrt_hz = 0.0;
  config.accel_bias_random_walk_m_s3_sqrt_hz = 0.0;
  config.gyro_scale_factor_error = 0.02;
  config.accel_scale_factor_error = -0.01;
  config.gyro_range_rad_s = 5.0;
  config.gyro_resolution_rad_s = 0.001;
  config.accel_resolution_m_s2 = 0.01;
  Imu imu(config, RandomStream(1));
  const ImuSample sample = imu.Measure(0.0, Eigen::Vector3d(1.0, -9.0, 0.00049), Eigen::Vector3d(0.0, 2.0, 9.81));
  EXPECT_NEAR(sample.angular_velocity_rad_s.x(), 1.02, 1e-12);  // (1 + 0.02) x 1
  EXPECT_NEAR(sample.angular_velocity_rad_s.y(), -5.0, 1e-12);  // saturated
  EXPECT_NEAR(sample.angular_velocity_rad_s.z(), 0.0, 1e-12);   // 0.0005 rounds to one LSB below half
  EXPECT_NEAR(sample.specific_force_m_s2.y(), 1.98, 1e-12);     // 0.99 x 2
  EXPECT_NEAR(sample.specific_force_m_s2.z(), 9.71, 1e-12);     // 0.99 x 9.81 = 9.7119 -> 9.71
}

TEST(ImuTest, GivenTurnOnBiasSigmaThenBiasesAcrossFlightsHaveThatSpread) {
  ImuConfig config;
  config.gyro_turn_on_bias_std_rad_s = 0.0087;
  config.accel_turn_on_bias_std_m_s2 = 0.196;
  double gyro_square = 0.0, accel_square = 0.0;
  const int flights = 2000;
  for (int flight = 0; flight < flights; ++flight) {
    const Imu imu(config, RandomStream(5, static_cast<std::uint64_t>(flight), "sensors.imu"));
    gyro_square += imu.gyro_bias_rad_s().squaredNorm();
    accel_square += imu.accel_bias_m_s2().squaredNorm();
  }
  // 6000 draws each: the sample sigma is within ~2 % (1 sigma ~ 0.9 %).
  EXPECT_NEAR(std::sqrt(gyro_square / (3.0 * flights)), 0.0087, 0.03 * 0.0087);
  EXPECT_NEAR(std::sqrt(accel_square / (3.0 * flights)), 0.196, 0.03 * 0.196);
}

TEST(ImuTest, GivenBiasProcessesSwitchedOnThenWhiteNoiseDrawsAreUnchanged) {
  ImuConfig plain;
  plain.gyro_bias_random_walk_rad_s2_sqrt_hz = 0.0;
  plain.accel_bias_random_walk_m_s3_sqrt_hz = 0.0;
  plain.gyro_resolution_rad_s = 0.0;
  plain.accel_resolution_m_s2 = 0.0;
  ImuConfig biased = plain;
  biased.gyro_turn_on_bias_std_rad_s = 0.01;
  Imu a(plain, RandomStream(9, 1, "sensors.imu"));
  Imu b(biased, RandomStream(9, 1, "sensors.imu"));
  for (int k = 0; k < 100; ++k) {
    const ImuSample sa = a.Measure(k * 0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const ImuSample sb = b.Measure(k * 0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    EXPECT_NEAR((sb.angular_velocity_rad_s - sa.angular_velocity_rad_s - b.gyro_bias_rad_s()).norm(), 0.0, 1e-15);
  }
}

TEST(ImuTest, GivenOutOfRangeParametersThenValidateNamesEachField) {
  ImuConfig config;
  config.rate_hz = 2000.0;
  config.gyro_noise_density_rad_s_sqrt_hz = -1.0;
  config.accel_bias_random_walk_m_s3_sqrt_hz = -1.0;
  config.latency_s = -0.1;
  const FieldErrors errors = config.Validate(1000.0);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].path, "rate_hz");
  EXPECT_EQ(errors[1].path, "gyro_noise_density_rad_s_sqrt_hz");
  EXPECT_EQ(errors[2].path, "accel_bias_random_walk_m_s3_sqrt_hz");
  EXPECT_EQ(errors[3].path, "latency_s");
  EXPECT_TRUE(ImuConfig{}.Validate(1000.0).empty());
}

}  // namespace
}  // namespace ridgeline::vehicle
