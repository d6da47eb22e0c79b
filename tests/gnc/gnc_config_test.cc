#include "gnc/gnc_config.h"

#include <gtest/gtest.h>

#include <string>

namespace ridgeline::gnc {
namespace {

ThrustLimits Limits() {
  ThrustLimits limits;
  limits.hover_thrust_n = 11.0;
  limits.min_thrust_n = 1.0;
  limits.max_thrust_n = 30.0;
  return limits;
}

bool HasErrorAt(const FieldErrors& errors, const std::string& path) {
  for (const FieldError& error : errors) {
    if (error.path == path) return true;
  }
  return false;
}

TEST(GncConfigTest, GivenEveryHeightControllerKindThenTheRegistryBuildsTheControllerOfThatName) {
  for (const auto& [kind, name] : EnumNames(HeightControllerKind{})) {
    HeightControlConfig config;
    config.controller = kind;
    const std::unique_ptr<HeightController> controller = MakeHeightController(config, Limits(), 9.81);
    ASSERT_NE(controller, nullptr) << name;
    EXPECT_EQ(controller->name(), name);
  }
}

TEST(GncConfigTest, GivenEveryEstimatorKindThenTheRegistryBuildsTheEstimatorOfThatName) {
  for (const auto& [kind, name] : EnumNames(EstimatorKind{})) {
    EstimatorConfig config;
    config.name = kind;
    const std::unique_ptr<StateEstimator> estimator = MakeStateEstimator(config, 9.81);
    ASSERT_NE(estimator, nullptr) << name;
    EXPECT_EQ(estimator->name(), name);
  }
}

TEST(GncConfigTest, GivenABadValueInEachSectionThenItsErrorIsUnderThatSectionsName) {
  HeightControlConfig height;
  height.pid.gains.ti_s = -1.0;
  height.cascade.max_climb_rate_m_s = 0.0;
  height.autopilot.max_climb_rate_m_s = -2.0;
  const FieldErrors height_errors = height.Validate();
  EXPECT_TRUE(HasErrorAt(height_errors, "pid/gains/ti_s"));
  EXPECT_TRUE(HasErrorAt(height_errors, "cascade/max_climb_rate_m_s"));
  EXPECT_TRUE(HasErrorAt(height_errors, "autopilot/max_climb_rate_m_s"));

  EstimatorConfig estimator;
  estimator.nav_ekf.core.covariance_rate_hz = 0.0;
  EXPECT_TRUE(HasErrorAt(estimator.Validate(), "nav_ekf/covariance_rate_hz"));
  EXPECT_TRUE(EstimatorConfig{}.Validate().empty());
  EXPECT_TRUE(HeightControlConfig{}.Validate().empty());
}

}  // namespace
}  // namespace ridgeline::gnc
