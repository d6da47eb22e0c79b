#include "gnc/height_setpoint_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace ridgeline::gnc {
namespace {

TEST(HeightSetpointGeneratorTest, ConstantClearanceReturnsTheSetClearanceExactly) {
  HeightSetpointGenerator generator(HeightSetpointConfig{}, 1.9);
  EXPECT_EQ(generator.Update(3.0, 2.0, 1e-3), 1.9);
  EXPECT_EQ(generator.Update(3.1, 1.52, 1e-3), 1.9);
}

TEST(HeightSetpointGeneratorTest, GivenTerrainStepWhenTerrainHoldThenSetpointFollowsFirstOrderSmoothing) {
  HeightSetpointConfig config;
  config.mode = "terrain_hold";
  config.smoothing_time_constant_s = 1.0;
  HeightSetpointGenerator generator(config, 1.9);
  const double z = 1.9, dt = 1e-3;
  generator.Update(z, 1.9, dt);  // terrain 0
  double worst = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    // Terrain stepped to 0.48 m; the vehicle holds z (clearance 1.42 m).
    const double setpoint = generator.Update(z, 1.42, dt);
    const double t = k * dt;
    const double smoothed_terrain = 0.48 * (1.0 - std::exp(-t / 1.0));
    worst = std::max(worst, std::abs((setpoint - 1.42) - (smoothed_terrain + 1.9 - z)));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(HeightSetpointGeneratorTest, GivenAltitudeHoldThenErrorIsAltitudeChange) {
  HeightSetpointConfig config;
  config.mode = "altitude_hold";
  HeightSetpointGenerator generator(config, 1.9);
  generator.Update(5.0, 1.9, 1e-3);
  EXPECT_NEAR(generator.Update(5.2, 1.62, 1e-3) - 1.62, 5.0 - 5.2, 1e-12);
}

TEST(HeightSetpointGeneratorTest, GivenClimbRateLimitThenAltitudeSetpointRamps) {
  HeightSetpointConfig config;
  config.max_climb_rate_m_s = 0.5;
  config.max_descent_rate_m_s = 0.5;
  HeightSetpointGenerator generator(config, 1.9);
  generator.Update(1.9, 1.9, 1e-3);
  for (int k = 0; k < 500; ++k) generator.Update(1.9, 1.42, 1e-3);  // 0.48 m box appeared
  EXPECT_NEAR(generator.altitude_setpoint_m(), 1.9 + 0.25, 1e-9);   // 0.5 m/s for 0.5 s
}

// A terrain hold that loses the range (range_timeout_s) over terrain that
// rises by Delta while it is lost: z = 2 m held throughout, c = 2 m, the
// terrain 0 before the loss and Delta = 1 m after it (clearance 1 m).
struct RangeLossRun {
  bool engaged_before_timeout;      ///< 0.05 s into the loss.
  double altitude_setpoint_lost_m;  ///< z_sp at the end of the loss.
  bool engaged_lost;
  double setpoint_at_return_m;  ///< h_sp at the first step with a valid range again.
  double setpoint_after_m;      ///< h_sp 10 s after the return.
};

RangeLossRun FlyRangeLoss(const std::string& relock, double timeout_s) {
  HeightSetpointConfig config;
  config.mode = "terrain_hold";
  config.range_timeout_s = timeout_s;
  config.relock = relock;
  HeightSetpointGenerator generator(config, 2.0);
  const double z = 2.0, dt = 1e-3, delta = 1.0;
  for (int k = 0; k < 2000; ++k) {
    generator.NoteRangeSample(true);
    generator.Update(z, 2.0, dt);
  }
  RangeLossRun run{};
  // 3 s without a valid sample; after the first 0.2 s the estimate drifts by Delta.
  for (int k = 1; k <= 3000; ++k) {
    generator.NoteRangeSample(false);
    generator.Update(z, k <= 200 ? 2.0 : 2.0 - delta * (k - 200) / 2800.0, dt);
    if (k == 50) run.engaged_before_timeout = generator.engaged();
  }
  run.altitude_setpoint_lost_m = generator.altitude_setpoint_m();
  run.engaged_lost = generator.engaged();
  generator.NoteRangeSample(true);
  run.setpoint_at_return_m = generator.Update(z, 2.0 - delta, dt);
  for (int k = 0; k < 10000; ++k) {
    generator.NoteRangeSample(true);
    run.setpoint_after_m = generator.Update(z, 2.0 - delta, dt);
  }
  return run;
}

TEST(HeightSetpointGeneratorTest, GivenARangeLossOverRisingTerrainThenTheHoldFreezesItsLockAndHoldsAltitude) {
  for (const char* relock : {"current", "stale"}) {
    SCOPED_TRACE(relock);
    const RangeLossRun run = FlyRangeLoss(relock, 0.1);
    EXPECT_TRUE(run.engaged_before_timeout);
    EXPECT_FALSE(run.engaged_lost);
    // Lost: z_sp = t_f + c with t_f frozen at the terrain before the loss (0).
    EXPECT_EQ(run.altitude_setpoint_lost_m, 2.0);
  }
}

TEST(HeightSetpointGeneratorTest, GivenTheRangeBackWhenRelockCurrentThenTheSetpointIsTheSetClearance) {
  const RangeLossRun run = FlyRangeLoss("current", 0.1);
  // t_f = t_now = 1 m: h_sp = t_now + c - z + h = c.
  EXPECT_NEAR(run.setpoint_at_return_m, 2.0, 1e-12);
  EXPECT_NEAR(run.setpoint_after_m, 2.0, 1e-12);
}

TEST(HeightSetpointGeneratorTest, GivenTheRangeBackWhenRelockStaleThenTheSetpointIsTheOldLock) {
  const RangeLossRun run = FlyRangeLoss("stale", 0.1);
  // t_f = t_lock = 0: h_sp = t_lock + c - z + h = c - Delta, at the return and 10 s on.
  EXPECT_NEAR(run.setpoint_at_return_m, 1.0, 1e-12);
  EXPECT_NEAR(run.setpoint_after_m, 1.0, 1e-12);
}

TEST(HeightSetpointGeneratorTest, GivenNoRangeTimeoutThenTheHoldSmoothsThroughTheLossAsBefore) {
  const RangeLossRun run = FlyRangeLoss("stale", 0.0);
  EXPECT_TRUE(run.engaged_lost);
  EXPECT_GT(run.altitude_setpoint_lost_m, 2.5);  // t_f followed the drifting estimate
  EXPECT_NEAR(run.setpoint_after_m, 2.0, 1e-4);  // converged: exp(-10) of the 1 m left
}

TEST(HeightSetpointGeneratorTest, GivenAGapShorterThanTheTimeoutThenTheSetpointIsAsWithoutTheGap) {
  HeightSetpointConfig config;
  config.mode = "terrain_hold";
  config.range_timeout_s = 0.1;
  config.relock = "stale";
  HeightSetpointGenerator gapped(config, 2.0);
  config.range_timeout_s = 0.0;
  HeightSetpointGenerator reference(config, 2.0);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double clearance = k < 1000 ? 2.0 : 1.5;  // a 0.5 m rise at 1 s
    gapped.NoteRangeSample(k < 1000 || k >= 1090);  // 90 ms without a valid sample
    worst = std::max(worst, std::abs(gapped.Update(2.0, clearance, 1e-3) - reference.Update(2.0, clearance, 1e-3)));
    EXPECT_TRUE(gapped.engaged()) << k;
  }
  EXPECT_EQ(worst, 0.0);
}

TEST(HeightSetpointGeneratorTest, GivenBadRangeLossOptionsThenValidationNamesTheField) {
  HeightSetpointConfig config;
  config.relock = "fresh";
  config.range_timeout_s = 0.5;  // with constant_clearance
  const FieldErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].path, "range_timeout_s");
  EXPECT_EQ(errors[1].path, "relock");
  config = HeightSetpointConfig{};
  config.mode = "terrain_hold";
  config.range_timeout_s = -1.0;
  ASSERT_EQ(config.Validate().size(), 1u);
  EXPECT_EQ(config.Validate()[0].path, "range_timeout_s");
  config.range_timeout_s = 0.1;
  config.relock = "stale";
  EXPECT_TRUE(config.Validate().empty());
}

}  // namespace
}  // namespace ridgeline::gnc
