#include "gnc/barometer_aid_source.h"

#include <gtest/gtest.h>

namespace ridgeline::gnc {
namespace {

using Core = NavigationFilterCore;
constexpr double kG = 9.81;

vehicle::BarometerSample Baro(double time, double altitude) {
  vehicle::BarometerSample sample;
  sample.time_s = time;
  sample.altitude_m = altitude;
  return sample;
}

TEST(BarometerAidSourceTest, GivenNoAltitudeThenTheFirstSampleSetsItAndShiftsTheTerrainWithIt) {
  // Given a core without any altitude aid (z = 0, t = 0, P_zz = 10^2).
  Core core(NavigationFilterCoreConfig{}, kG);
  BarometerAidSource source(BarometerAidConfig{});
  AidSourceStatus status;
  source.Control(Baro(0.02, 5.0), &core, &status);
  // Then z and t move by 5 m together (the clearance unchanged), and the
  // sample then fuses with zero innovation: P_zz = 100 R / (100 + R), R = 0.08^2.
  const double r = 0.08 * 0.08;
  EXPECT_TRUE(core.altitude_aided());
  EXPECT_DOUBLE_EQ(core.position_m().z(), 5.0);
  EXPECT_DOUBLE_EQ(core.terrain_m(), 5.0);
  EXPECT_NEAR(core.covariance()(Core::kZ, Core::kZ), 100.0 * r / (100.0 + r), 1e-15);
  EXPECT_EQ(status.fused_count, 1);
}

TEST(BarometerAidSourceTest, GivenKnownAltitudeThenOneSampleIsTheScalarKalmanUpdate) {
  // Given z = 2 m known with sigma 0.1 m, uncorrelated with the terrain.
  Core core(NavigationFilterCoreConfig{}, kG);
  core.ResetVertical(2.0, 0.1, 0.0, 0.1);
  const double t_before = core.terrain_m();
  BarometerAidSource source(BarometerAidConfig{});
  AidSourceStatus status;
  // When the barometer reads 2.1 m.
  source.Control(Baro(0.02, 2.1), &core, &status);
  // Then K = 0.01 / (0.01 + 0.0064): z = 2 + 0.1 K, P_zz = 0.01 0.0064 / 0.0164;
  // the terrain (uncorrelated) does not move.
  const double k = 0.01 / 0.0164;
  EXPECT_NEAR(status.innovation, 0.1, 1e-15);
  EXPECT_NEAR(status.innovation_variance, 0.0164, 1e-15);
  EXPECT_NEAR(core.position_m().z(), 2.0 + 0.1 * k, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kZ, Core::kZ), 0.01 * 0.0064 / 0.0164, 1e-15);
  EXPECT_EQ(core.terrain_m(), t_before);
  // And a reading 1 m off (7.8 sigma of the new S) is gated out.
  source.Control(Baro(0.04, 3.1), &core, &status);
  EXPECT_TRUE(status.rejected);
  EXPECT_EQ(status.rejected_count, 1);
  EXPECT_NEAR(core.position_m().z(), 2.0 + 0.1 * k, 1e-15);
}

}  // namespace
}  // namespace ridgeline::gnc
