#include "gnc/magnetometer_aid_source.h"

#include <gtest/gtest.h>

#include <numbers>

namespace ridgeline::gnc {
namespace {

using Core = NavigationFilterCore;
constexpr double kG = 9.81;

vehicle::MagnetometerSample Field(const Eigen::Vector3d& body) {
  vehicle::MagnetometerSample sample;
  sample.field_body_gauss = body;
  return sample;
}

TEST(MagnetometerAidSourceTest, GivenAnUnalignedHeadingThenTheFirstSampleTurnsTheAttitudeOntoTheField) {
  // Given a core levelled by one IMU sample (yaw 0) and a field along body
  // +x, pointing down: magnetic north is world +y, so the heading is 90 deg off.
  Core core(NavigationFilterCoreConfig{}, kG);
  vehicle::ImuSample imu;
  imu.time_s = 1e-3;
  imu.specific_force_m_s2 = Eigen::Vector3d(0.0, 0.0, kG);
  core.Predict(imu, 1e-3);
  MagnetometerAidSource source(MagnetometerAidConfig{});
  AidSourceStatus status;
  const Eigen::Vector3d field(0.2, 0.0, -0.4);
  source.Control(Field(field), &core, &status);
  // Then the field in the world points north, and Var(yaw) = hy^2 P_yy + R
  // with hy = -u_z / u_h = 2 (hx = 0): 4 0.05^2 + 0.05^2 (P_xx, P_yy at start: 0.05^2).
  const Eigen::Vector3d world = core.rotation() * field;
  EXPECT_TRUE(core.heading_aligned());
  EXPECT_NEAR(world.x(), 0.0, 1e-12);
  EXPECT_NEAR(world.y(), 0.2, 1e-12);
  EXPECT_NEAR(core.covariance()(Core::kYaw, Core::kYaw), 5.0 * 0.05 * 0.05, 1e-12);
  EXPECT_EQ(status.fused_count, 1);
  // And the same field again fuses with zero innovation.
  source.Control(Field(field), &core, &status);
  EXPECT_EQ(status.fused_count, 2);
  EXPECT_NEAR(status.innovation, 0.0, 1e-12);
}

TEST(MagnetometerAidSourceTest, GivenAVerticalFieldThenTheSampleIsRejected) {
  Core core(NavigationFilterCoreConfig{}, kG);
  core.InitialiseNavigation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  MagnetometerAidSource source(MagnetometerAidConfig{});
  AidSourceStatus status;
  source.Control(Field(Eigen::Vector3d(0.0, 0.0, -0.4)), &core, &status);
  EXPECT_TRUE(status.rejected);
  EXPECT_EQ(status.rejected_count, 1);
}

TEST(MagnetometerAidSourceTest, GivenAnAlignedHeadingThenOneSampleIsTheScalarKalmanUpdateOnYaw) {
  // Given a level launch state (yaw sigma 0.1 rad, tilt 0.05 rad) and a
  // horizontal field 0.1 rad east of north: H = (0, 0, 1), innovation 0.1.
  Core core(NavigationFilterCoreConfig{}, kG);
  core.InitialiseNavigation(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  MagnetometerAidSource source(MagnetometerAidConfig{});
  AidSourceStatus status;
  const double angle = 0.5 * std::numbers::pi - 0.1;
  source.Control(Field(Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0)), &core, &status);
  // Then S = 0.01 + 0.0025, P_yaw = 0.01 0.0025 / 0.0125 = 0.002.
  EXPECT_NEAR(status.innovation, 0.1, 1e-12);
  EXPECT_NEAR(status.innovation_variance, 0.0125, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kYaw, Core::kYaw), 0.002, 1e-15);
}

}  // namespace
}  // namespace ridgeline::gnc
