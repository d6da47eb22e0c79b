#include "gnc/navigation_filter_core.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ridgeline::gnc {
namespace {

using Core = NavigationFilterCore;
constexpr double kG = 9.81;

vehicle::ImuSample Hover(double time) {
  vehicle::ImuSample sample;
  sample.time_s = time;
  sample.specific_force_m_s2 = Eigen::Vector3d(0.0, 0.0, kG);
  return sample;
}

Core LevelCore(const NavigationFilterCoreConfig& config = {}) {
  Core core(config, kG);
  core.InitialiseNavigation(Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  return core;
}

TEST(NavigationFilterCoreTest, GivenKnownCovarianceThenScalarFusionIsTheHandComputedKalmanUpdate) {
  // Given P with only p_z and t: P_zz = 0.04, P_tt = 0.09, P_zt = 0.01, and
  // a measurement of p_z (H = e_z) with R = 0.01 and innovation 0.1.
  Core core = LevelCore();
  Core::Matrix& p = core.mutable_covariance();
  p.setZero();
  p(Core::kZ, Core::kZ) = 0.04;
  p(Core::kTerrain, Core::kTerrain) = 0.09;
  p(Core::kZ, Core::kTerrain) = p(Core::kTerrain, Core::kZ) = 0.01;
  const Core::Vector ph = core.covariance().col(Core::kZ);
  AidSourceStatus status;
  ASSERT_TRUE(core.FuseScalar(ph, 0.04, 0.1, 0.01, 5.0, &status));
  // Then S = 0.05, K = (0.8 on z, 0.2 on t): z += 0.08, t += 0.02, and
  // P - K S K^T: P_zz = 0.008, P_zt = 0.002, P_tt = 0.088.
  EXPECT_NEAR(status.innovation_variance, 0.05, 1e-15);
  EXPECT_NEAR(status.test_ratio, 0.01 / (25.0 * 0.05), 1e-15);
  EXPECT_EQ(status.fused_count, 1);
  EXPECT_NEAR(core.position_m().z(), 2.08, 1e-15);
  EXPECT_NEAR(core.terrain_m(), 0.02, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kZ, Core::kZ), 0.008, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kZ, Core::kTerrain), 0.002, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kTerrain, Core::kZ), 0.002, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kTerrain, Core::kTerrain), 0.088, 1e-15);
  EXPECT_NEAR(core.position_correction_m().z(), 0.08, 1e-15);
}

TEST(NavigationFilterCoreTest, GivenInnovationBeyondTheGateThenNothingChanges) {
  Core core = LevelCore();
  const Core::Matrix before = core.covariance();
  const Core::Vector ph = before.col(Core::kZ);
  AidSourceStatus status;
  // sqrt(S) = sqrt(0.25 + 0.01) = 0.51: 3 m is beyond 5 sigma.
  EXPECT_FALSE(core.FuseScalar(ph, before(Core::kZ, Core::kZ), 3.0, 0.01, 5.0, &status));
  EXPECT_TRUE(status.rejected);
  EXPECT_EQ(status.rejected_count, 1);
  EXPECT_EQ(core.position_m().z(), 2.0);
  EXPECT_EQ(core.covariance(), before);
}

TEST(NavigationFilterCoreTest, GivenZeroCovarianceThenOnePredictionAddsTheProcessNoise) {
  // Given a level hover with P = 0 except the gyro bias, sigma_bg^2 = 1e-4.
  NavigationFilterCoreConfig config;
  Core core = LevelCore(config);
  core.mutable_covariance().setZero();
  for (int axis = 0; axis < 3; ++axis) core.mutable_covariance()(Core::kGyroBias + axis, Core::kGyroBias + axis) = 1e-4;
  // When 10 IMU samples of 1 ms make one covariance interval T = 10 ms.
  for (int k = 1; k <= 10; ++k) core.Predict(Hover(k * 1e-3), 1e-3);
  // Then P = F P F^T + Q with F_theta,bg = -T I: P_theta = T^2 1e-4 + q_g^2 T,
  // P_theta,bg = -T 1e-4; velocity q_a^2 T, position q_a^2 T^3/3, p-v
  // q_a^2 T^2/2, accelerometer bias q_ba^2 T, terrain q_t^2 T (no horizontal speed).
  const double t = 0.01;
  const Core::Matrix& p = core.covariance();
  const double qa = 0.01 * 0.01;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(p(Core::kAttitude + axis, Core::kAttitude + axis), t * t * 1e-4 + 1e-6 * t, 1e-20);
    EXPECT_NEAR(p(Core::kAttitude + axis, Core::kGyroBias + axis), -t * 1e-4, 1e-19);
    EXPECT_NEAR(p(Core::kGyroBias + axis, Core::kGyroBias + axis), 1e-4 + 1e-8 * t, 1e-18);
    EXPECT_NEAR(p(Core::kVelocity + axis, Core::kVelocity + axis), qa * t, 1e-20);
    EXPECT_NEAR(p(Core::kPosition + axis, Core::kPosition + axis), qa * t * t * t / 3.0, 1e-24);
    EXPECT_NEAR(p(Core::kPosition + axis, Core::kVelocity + axis), qa * t * t / 2.0, 1e-22);
    EXPECT_NEAR(p(Core::kAccelBias + axis, Core::kAccelBias + axis), 1e-6 * t, 1e-20);
  }
  EXPECT_NEAR(p(Core::kTerrain, Core::kTerrain), 0.01 * t, 1e-18);
}

TEST(NavigationFilterCoreTest, GivenConstantVelocityThenTheHistoryInterpolatesBetweenSamples) {
  // Given 1 m/s along x from x = 0, level hover, 1 kHz.
  Core core(NavigationFilterCoreConfig{}, kG);
  core.InitialiseNavigation(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Quaterniond::Identity());
  for (int k = 1; k <= 20; ++k) core.Predict(Hover(k * 1e-3), 1e-3);
  // Then the state half-way between two samples is x = t, and a time
  // before the oldest entry is refused.
  Eigen::Vector3d position, velocity;
  ASSERT_TRUE(core.StateAt(0.0105, &position, &velocity));
  EXPECT_NEAR(position.x(), 0.0105, 1e-12);
  EXPECT_NEAR(velocity.x(), 1.0, 1e-12);
  EXPECT_FALSE(core.StateAt(0.0005, &position, &velocity));
}

}  // namespace
}  // namespace ridgeline::gnc
