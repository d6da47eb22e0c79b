#include "gnc/range_aid_source.h"

#include <gtest/gtest.h>

namespace ridgeline::gnc {
namespace {

using Core = NavigationFilterCore;
constexpr double kG = 9.81;

vehicle::RangeSample Range(double time, double range) {
  vehicle::RangeSample sample;
  sample.time_s = time;
  sample.range_m = range;
  sample.valid = true;
  return sample;
}

/// Level at z = 2 m, no terrain yet.
Core LevelCore() {
  Core core(NavigationFilterCoreConfig{}, kG);
  core.InitialiseNavigation(Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  return core;
}

TEST(RangeAidSourceTest, GivenFirstValidSampleThenTheTerrainIsSetUnderTheVehicle) {
  Core core = LevelCore();
  RangeAidSource source(RangeAidConfig{});
  EstimatorStatus status;
  const double p_zz = core.covariance()(Core::kZ, Core::kZ);
  source.Control(Range(0.01, 1.5), 1.0, &core, &status);
  // t = z - h, Var t = P_zz + R, R = 0.025^2 + 0.01^2/12 + (0.01 1.5)^2.
  const double r = 0.025 * 0.025 + 0.01 * 0.01 / 12.0 + 0.015 * 0.015;
  EXPECT_TRUE(core.terrain_initialised());
  EXPECT_DOUBLE_EQ(core.terrain_m(), 0.5);
  EXPECT_NEAR(core.covariance()(Core::kTerrain, Core::kTerrain), p_zz + r, 1e-15);
  EXPECT_EQ(core.covariance()(Core::kTerrain, Core::kZ), p_zz);
  EXPECT_EQ(status.range.fused_count, 1);
}

TEST(RangeAidSourceTest, GivenKnownCovarianceThenOneFusionIsTheHandComputedKalmanUpdate) {
  // Given a level vehicle with the terrain set (t = 0 under z = 2) and then
  // P reduced to P_zz = 0.04, P_tt = 0.09, P_zt = 0.01; R = 0.1^2.
  RangeAidConfig config;
  config.range_noise_std_m = 0.1;
  config.range_resolution_m = 0.0;
  config.range_scale_error = 0.0;
  Core core = LevelCore();
  RangeAidSource source(config);
  EstimatorStatus status;
  source.Control(Range(0.01, 2.0), 1.0, &core, &status);
  ASSERT_DOUBLE_EQ(core.terrain_m(), 0.0);
  Core::Matrix& p = core.mutable_covariance();
  p.setZero();
  p(Core::kZ, Core::kZ) = 0.04;
  p(Core::kTerrain, Core::kTerrain) = 0.09;
  p(Core::kZ, Core::kTerrain) = p(Core::kTerrain, Core::kZ) = 0.01;
  // When a range of 1.94 m arrives (innovation -0.06 m).
  source.Control(Range(0.02, 1.94), 1.0, &core, &status);
  // Then H = e_z - e_t: P H^T = (0.03 on z, -0.08 on t), S = 0.11 + 0.01 = 0.12,
  // K = (0.25, -2/3): z = 2 - 0.015, t = 0.04; P - K S K^T:
  // P_zz = 0.04 - 0.0009/0.12, P_zt = 0.01 + 0.0024/0.12, P_tt = 0.09 - 0.0064/0.12.
  EXPECT_EQ(status.range.fused_count, 2);
  EXPECT_NEAR(status.range.innovation, -0.06, 1e-15);
  EXPECT_NEAR(status.range.innovation_variance, 0.12, 1e-15);
  EXPECT_NEAR(core.position_m().z(), 1.985, 1e-15);
  EXPECT_NEAR(core.terrain_m(), 0.04, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kZ, Core::kZ), 0.0325, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kZ, Core::kTerrain), 0.03, 1e-15);
  EXPECT_NEAR(core.covariance()(Core::kTerrain, Core::kTerrain), 0.09 - 0.0064 / 0.12, 1e-15);
}

TEST(RangeAidSourceTest, GivenAgreeingRejectionsThenTheTerrainResetsOnTheConfiguredSample) {
  // Given the terrain set at 0 under z = 2 and a 0.5 m step up (a box):
  // 1.5 m readings are 12 sigma off (S = 2 R after the reset).
  Core core = LevelCore();
  RangeAidConfig config;
  RangeAidSource source(config);
  EstimatorStatus status;
  source.Control(Range(0.0, 2.0), 1.0, &core, &status);
  for (int k = 1; k < config.terrain_reset_samples; ++k) {
    source.Control(Range(0.0025 * k, 1.5 + (k % 2 == 0 ? 0.05 : -0.05)), 1.0, &core, &status);
    EXPECT_EQ(source.pending_rejections(), k);
  }
  // Then the first 7 are gated out without touching the state; the 8th
  // resets t to z - h, the vehicle states unchanged.
  EXPECT_EQ(status.terrain_resets, 0);
  EXPECT_EQ(status.range.rejected_count, config.terrain_reset_samples - 1);
  EXPECT_DOUBLE_EQ(core.terrain_m(), 0.0);
  source.Control(Range(0.0025 * config.terrain_reset_samples, 1.5), 1.0, &core, &status);
  EXPECT_EQ(status.terrain_resets, 1);
  EXPECT_EQ(source.pending_rejections(), 0);
  EXPECT_DOUBLE_EQ(core.position_m().z(), 2.0);
  EXPECT_DOUBLE_EQ(core.terrain_m(), 0.5);
}

TEST(RangeAidSourceTest, GivenRejectionsThatDisagreeThenTheTerrainIsNotReset) {
  // Given readings alternating 1.5 m and 1.2 m (spread 0.3 m > 0.15 m).
  Core core = LevelCore();
  RangeAidSource source(RangeAidConfig{});
  EstimatorStatus status;
  source.Control(Range(0.0, 2.0), 1.0, &core, &status);
  for (int k = 1; k <= 40; ++k) source.Control(Range(0.0025 * k, k % 2 == 0 ? 1.5 : 1.2), 1.0, &core, &status);
  EXPECT_EQ(status.terrain_resets, 0);
  EXPECT_EQ(status.range.rejected_count, 40);
  EXPECT_LE(source.pending_rejections(), 1);
}

TEST(RangeAidSourceTest, GivenUnchangedReadingsWhileTheAltitudeMovesThenTheTwentiethIsStuck) {
  // Given a reading frozen at 2.0 m while the altitude estimate climbs 1 cm
  // per sample (a wide gate, so every sample fuses until the stuck check).
  RangeAidConfig config;
  config.range_gate_sigma = 1e3;
  Core core = LevelCore();
  RangeAidSource source(config);
  EstimatorStatus status;
  for (int k = 1; k < config.stuck_samples; ++k) {
    core.mutable_position_m().z() = 2.0 + 0.01 * k;
    source.Control(Range(0.0025 * k, 2.0), 1.0, &core, &status);
  }
  // Then 19 readings pass; the 20th (19 cm of climb since the first) is stuck.
  EXPECT_EQ(status.range_stuck_rejections, 0);
  EXPECT_EQ(status.range.rejected_count, 0);
  core.mutable_position_m().z() = 2.0 + 0.01 * config.stuck_samples;
  source.Control(Range(0.0025 * config.stuck_samples, 2.0), 1.0, &core, &status);
  EXPECT_EQ(status.range_stuck_rejections, 1);
  EXPECT_TRUE(status.range.rejected);
  EXPECT_EQ(status.terrain_resets, 0);
}

TEST(RangeAidSourceTest, GivenUnchangedReadingsAtAConstantAltitudeThenNoneIsStuck) {
  Core core = LevelCore();
  RangeAidSource source(RangeAidConfig{});
  EstimatorStatus status;
  for (int k = 1; k <= 60; ++k) {
    core.mutable_position_m().z() = 2.0;
    source.Control(Range(0.0025 * k, 2.0), 1.0, &core, &status);
  }
  EXPECT_EQ(status.range_stuck_rejections, 0);
  EXPECT_EQ(status.range.rejected_count, 0);
}

TEST(RangeAidSourceTest, GivenSamplesOutsideTheLimitsThenControlRejectsThem) {
  Core core = LevelCore();
  RangeAidSource source(RangeAidConfig{});
  EstimatorStatus status;
  vehicle::RangeSample invalid = Range(0.0, 2.0);
  invalid.valid = false;
  source.Control(invalid, 1.0, &core, &status);
  source.Control(Range(0.01, 0.04), 1.0, &core, &status);  // under min_range_m
  source.Control(Range(0.02, 40.0), 1.0, &core, &status);  // the unit's max report
  source.Control(Range(0.03, 2.0), 0.70, &core, &status);  // beyond 45 degrees of tilt
  EXPECT_EQ(status.range.rejected_count, 4);
  EXPECT_FALSE(core.terrain_initialised());
}

/// Flies the latch sequence at 400 Hz: 1 s of consistent ranges, 0.5 s of
/// readings alternating by 1 m (range rate 400 m/s against v_z: every
/// sample's ratio clipped at 10), then consistent ranges until `end_s`.
/// The vehicle moves at `climb_m_s` (its position set each sample, v_z in
/// the state) over flat ground; consistent readings alternate by 1 cm so
/// none is stuck. Returns the time the range became consistent again (-1:
/// never) and the time of the last sample whose low-passed ratio was >= 1.
struct LatchRun {
  double recovered_s = -1.0;
  double last_inconsistent_s = -1.0;
  EstimatorStatus status;
};

LatchRun FlyLatchSequence(const RangeAidConfig& config, double climb_m_s, double end_s) {
  Core core(NavigationFilterCoreConfig{}, kG);
  core.InitialiseNavigation(Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d(0.0, 0.0, climb_m_s),
                            Eigen::Quaterniond::Identity());
  RangeAidSource source(config);
  LatchRun run;
  bool was_consistent = true;
  for (int k = 1; 0.0025 * k <= end_s; ++k) {
    const double t = 0.0025 * k;
    const double z = 2.0 + climb_m_s * t;
    core.mutable_position_m().z() = z;
    core.mutable_velocity_m_s().z() = climb_m_s;
    core.mutable_terrain_m() = 0.0;
    const bool burst = t > 1.0 && t <= 1.5;
    const double range = burst ? z + (k % 2 == 0 ? 1.0 : 0.0) : z + (k % 2 == 0 ? 0.01 : 0.0);
    source.Control(Range(t, range), 1.0, &core, &run.status);
    if (run.status.range_kinematic_test_ratio >= 1.0) run.last_inconsistent_s = t;
    if (!was_consistent && run.status.range_kinematically_consistent && run.recovered_s < 0.0) run.recovered_s = t;
    was_consistent = run.status.range_kinematically_consistent;
  }
  return run;
}

TEST(RangeAidSourceTest, GivenConsistencyGatingWhenHoveringThenAnInconsistentRangeStaysLatchedOff) {
  // PX4 EKF2: consistency returns only with |v_z| > 0.5 m/s, so a level
  // flight never clears it.
  RangeAidConfig config;
  config.kinematic_consistency_gating = true;
  const LatchRun run = FlyLatchSequence(config, 0.0, 30.0);
  EXPECT_GT(run.last_inconsistent_s, 1.0);
  EXPECT_LT(run.last_inconsistent_s, 5.0);
  EXPECT_FALSE(run.status.range_kinematically_consistent);
  EXPECT_LT(run.recovered_s, 0.0);
  EXPECT_EQ(run.status.range_inconsistent_onsets, 1);
  // Every sample from the onset on is refused: more than 25 s at 400 Hz.
  EXPECT_GT(run.status.range_inconsistent_rejections, 25 * 400);
}

TEST(RangeAidSourceTest, GivenConsistencyGatingWhenClimbingThenTheLatchHoldsForExactlyTheRecoveryTime) {
  for (const double hold : {1.0, 2.5}) {
    RangeAidConfig config;
    config.kinematic_consistency_gating = true;
    config.kinematic_recovery_time_s = hold;
    const LatchRun run = FlyLatchSequence(config, 1.0, 12.0);
    ASSERT_GT(run.last_inconsistent_s, 1.0) << hold;
    // The first sample more than `hold` after the last inconsistent one.
    EXPECT_GT(run.recovered_s, run.last_inconsistent_s + hold - 1e-9) << hold;
    EXPECT_LE(run.recovered_s, run.last_inconsistent_s + hold + 0.0025 + 1e-9) << hold;
    EXPECT_TRUE(run.status.range_kinematically_consistent) << hold;
  }
}

TEST(RangeAidSourceTest, GivenConsistencyGatingWithoutASpeedConditionThenHoveringRecoversAfterTheRecoveryTime) {
  RangeAidConfig config;
  config.kinematic_consistency_gating = true;
  config.kinematic_recovery_min_speed_m_s = 0.0;
  const LatchRun run = FlyLatchSequence(config, 0.0, 10.0);
  EXPECT_GT(run.recovered_s, run.last_inconsistent_s + 1.0 - 1e-9);
  EXPECT_LE(run.recovered_s, run.last_inconsistent_s + 1.0025 + 1e-9);
}

TEST(RangeAidSourceTest, GivenNoConsistencyGatingThenAnInconsistentRangeIsStillFused) {
  const LatchRun run = FlyLatchSequence(RangeAidConfig{}, 0.0, 10.0);
  EXPECT_GT(run.last_inconsistent_s, 1.0);                 // flagged ...
  EXPECT_TRUE(run.status.range_kinematically_consistent);  // ... and not acted on
  EXPECT_EQ(run.status.range_inconsistent_rejections, 0);
  EXPECT_GT(run.status.range.fused_count, 3000);
}

}  // namespace
}  // namespace ridgeline::gnc
