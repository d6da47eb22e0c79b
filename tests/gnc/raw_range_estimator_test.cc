#include "gnc/raw_range_estimator.h"

#include <gtest/gtest.h>

#include <vector>

namespace ridgeline::gnc {
namespace {

vehicle::RangeSample Range(double time, double range) {
  vehicle::RangeSample sample;
  sample.time_s = time;
  sample.range_m = range;
  sample.valid = true;
  return sample;
}

/// Heights the estimator reports for `readings` at 400 Hz, level.
std::vector<double> Heights(const RawRangeConfig& config, const std::vector<double>& readings) {
  RawRangeEstimator estimator(config);
  std::vector<double> heights;
  for (std::size_t k = 0; k < readings.size(); ++k) {
    estimator.FuseRange(Range(0.0025 * static_cast<double>(k + 1), readings[k]), 1.0);
    heights.push_back(estimator.estimate().height_above_ground_m);
  }
  return heights;
}

TEST(RawRangeEstimatorTest, GivenNoGlitchHandlingThenAStepGoesStraightIntoTheHeight) {
  const std::vector<double> heights = Heights(RawRangeConfig{}, {3.0, 3.0, 0.5, 0.5, 0.5});
  EXPECT_DOUBLE_EQ(heights[2], 0.5);
}

TEST(RawRangeEstimatorTest, GivenAStepBeyondTheGlitchThresholdThenItIsHeldThenTheSurfaceIsReset) {
  // ArduPilot: 2 m threshold, 3 same-sign glitches make a new surface, whose
  // reset keeps the tracked height continuous.
  RawRangeConfig config;
  config.glitch_threshold_m = 2.0;
  config.glitch_samples = 3;
  const std::vector<double> heights = Heights(config, {3.0, 3.0, 0.5, 0.5, 0.5, 0.6, 1.0, 3.0});
  EXPECT_DOUBLE_EQ(heights[2], 3.0);  // glitch 1 dropped
  EXPECT_DOUBLE_EQ(heights[3], 3.0);  // glitch 2 dropped
  EXPECT_DOUBLE_EQ(heights[4], 3.0);  // glitch 3: surface reset, offset +2.5 m
  // Then readings rising without a jump (a beam scanning down a wall) keep
  // the offset: the reported height reads 2.5 m high.
  EXPECT_DOUBLE_EQ(heights[5], 3.1);
  EXPECT_DOUBLE_EQ(heights[6], 3.5);
  EXPECT_DOUBLE_EQ(heights[7], 3.5);  // a +2 m jump is a glitch again: dropped
}

TEST(RawRangeEstimatorTest, GivenAStepBelowTheThresholdOrAnIsolatedGlitchThenTheTrackedSurfaceIsKept) {
  RawRangeConfig config;
  config.glitch_threshold_m = 2.0;
  const std::vector<double> heights = Heights(config, {3.0, 3.0, 2.0, 2.0, 0.5, 0.4, 2.0, 2.0});
  EXPECT_DOUBLE_EQ(heights[2], 2.0);  // 1 m: not a glitch
  EXPECT_DOUBLE_EQ(heights[4], 0.5);  // 1.5 m: not a glitch either
  EXPECT_DOUBLE_EQ(heights[6], 2.0);
  // One isolated jump beyond the threshold is dropped and the count restarts.
  RawRangeConfig strict = config;
  strict.glitch_threshold_m = 1.0;
  const std::vector<double> isolated = Heights(strict, {3.0, 3.0, 0.5, 3.0, 3.0});
  EXPECT_DOUBLE_EQ(isolated[2], 3.0);
  EXPECT_DOUBLE_EQ(isolated[3], 3.0);
  EXPECT_DOUBLE_EQ(isolated[4], 3.0);
}

TEST(RawRangeEstimatorTest, GivenBadGlitchSettingsThenValidateNamesThem) {
  RawRangeConfig config;
  config.glitch_threshold_m = -1.0;
  config.glitch_samples = 0;
  const FieldErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_EQ(errors[0].path, "glitch_threshold_m");
  EXPECT_EQ(errors[1].path, "glitch_samples");
}

}  // namespace
}  // namespace ridgeline::gnc
