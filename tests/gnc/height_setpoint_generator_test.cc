#include "gnc/height_setpoint_generator.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace ridgeline::gnc
