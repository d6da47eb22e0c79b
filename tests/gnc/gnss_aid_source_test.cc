#include "gnc/gnss_aid_source.h"

#include <gtest/gtest.h>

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

vehicle::GnssSample Fix(double time, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
  vehicle::GnssSample sample;
  sample.time_s = sample.measured_at_s = time;
  sample.valid = true;
  sample.position_m = position;
  sample.velocity_m_s = velocity;
  sample.horizontal_accuracy_m = 0.5;
  sample.speed_accuracy_m_s = 0.2;
  return sample;
}

TEST(GnssAidSourceTest, GivenNoHorizontalPositionThenTheFirstFixResetsAndTheNextFuses) {
  // Given a level core at rest without a horizontal position.
  Core core(NavigationFilterCoreConfig{}, kG);
  for (int k = 1; k <= 5; ++k) core.Predict(Hover(k * 1e-3), 1e-3);
  GnssAidSource source(GnssAidConfig{});
  AidSourceStatus status;
  // When a fix at (3, 4) m, 0 m/s arrives, then one at (3.5, 4) m.
  source.Control(Fix(0.005, Eigen::Vector3d(3.0, 4.0, 0.0), Eigen::Vector3d::Zero()), &core, &status);
  // Then the first sets p_x, p_y and v with the fix's accuracies.
  EXPECT_TRUE(core.horizontal_aided());
  EXPECT_DOUBLE_EQ(core.position_m().x(), 3.0);
  EXPECT_DOUBLE_EQ(core.position_m().y(), 4.0);
  EXPECT_DOUBLE_EQ(core.covariance()(Core::kPosition, Core::kPosition), 0.25);
  EXPECT_DOUBLE_EQ(core.covariance()(Core::kVelocity, Core::kVelocity), 0.04);
  EXPECT_EQ(core.covariance()(Core::kPosition, Core::kVelocity), 0.0);
  EXPECT_EQ(status.fused_count, 1);
  core.Predict(Hover(0.006), 1e-3);  // the history's newest entry now holds the reset state
  source.Control(Fix(0.006, Eigen::Vector3d(3.5, 4.0, 0.0), Eigen::Vector3d::Zero()), &core, &status);
  // And the second (no covariance prediction in between) fuses p_x with S = 0.25 + 0.25, K = 0.5: x = 3.25, P = 0.125.
  EXPECT_EQ(status.fused_count, 2);
  EXPECT_NEAR(core.position_m().x(), 3.25, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kPosition, Core::kPosition), 0.125, 1e-15);
  EXPECT_NEAR(status.test_ratio, 0.25 / (25.0 * 0.5), 1e-15);
}

TEST(GnssAidSourceTest, GivenALateFixThenTheInnovationIsAgainstTheStateAtItsTimeOfValidity) {
  // Given 1 m/s along x from x = 0 (launch state), 200 IMU samples.
  Core core(NavigationFilterCoreConfig{}, kG);
  core.InitialiseNavigation(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Quaterniond::Identity());
  for (int k = 1; k <= 200; ++k) core.Predict(Hover(k * 1e-3), 1e-3);
  GnssAidSource source(GnssAidConfig{});
  AidSourceStatus status;
  // When a fix measured at 0.08 s (x = 0.08) arrives at 0.2 s.
  vehicle::GnssSample fix = Fix(0.2, Eigen::Vector3d(0.08, 0.0, 0.0), Eigen::Vector3d(1.0, 0.0, 0.0));
  fix.measured_at_s = 0.08;
  source.Control(fix, &core, &status);
  // Then it agrees with the state then: zero innovation on every component.
  EXPECT_EQ(status.fused_count, 1);
  EXPECT_NEAR(status.innovation, 0.0, 1e-12);
  EXPECT_NEAR(core.position_m().x(), 0.2, 1e-12);
  // And a fix older than the history is rejected.
  fix.measured_at_s = 0.0;
  source.Control(fix, &core, &status);
  EXPECT_EQ(status.rejected_count, 1);
}

TEST(GnssAidSourceTest, GivenNoFixThenNothingIsCounted) {
  Core core(NavigationFilterCoreConfig{}, kG);
  GnssAidSource source(GnssAidConfig{});
  AidSourceStatus status;
  vehicle::GnssSample fix;
  source.Control(fix, &core, &status);
  EXPECT_EQ(status.fused_count + status.rejected_count, 0);
  EXPECT_FALSE(core.horizontal_aided());
}

}  // namespace
}  // namespace ridgeline::gnc
