#include "gnc/range_tilt_correction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vehicle/rangefinder.h"

namespace ridgeline::gnc {
namespace {

world::WorldSpec FlatWorld() {
  world::WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-40.0, 40.0);
  spec.y_range_m = Eigen::Vector2d(-10.0, 10.0);
  spec.ceiling_m = 45.0;
  return spec;
}

/// Clearance the estimators are handed: the sensor's range times the cosine of `correction`.
double CorrectedHeight(RangeTiltCorrection correction, double mount_pitch_deg, double body_pitch_rad, double height_m) {
  const world::OccupancyMap map(FlatWorld());
  vehicle::RangefinderConfig config;
  config.noise_std_m = 0.0;
  config.resolution_m = 0.0;
  config.mount_pitch_deg = mount_pitch_deg;
  vehicle::Rangefinder rangefinder(config, RandomStream(1));
  vehicle::VehicleState state;
  state.position_m = Eigen::Vector3d(0.2, -0.1, height_m);
  state.attitude = vehicle::FromEulerAngles(Eigen::Vector3d(0.0, body_pitch_rad, 0.3));
  const vehicle::RangeSample sample = rangefinder.Sample(state, map);
  EXPECT_TRUE(sample.valid);
  return sample.range_m * RangeCosTilt(correction, state.attitude.toRotationMatrix(), rangefinder.axis_body());
}

// A 40 m slant range along a beam 45 degrees off the vertical: the ground is
// 40 cos(45 deg) = 28.284 m below, and the uncorrected range reads
// 40 (1 - cos 45 deg) = 11.716 m too high.
constexpr double kSlantM = 39.99;
const double kHeightM = kSlantM * std::cos(std::numbers::pi / 4.0);
const double kUncorrectedErrorM = kSlantM * (1.0 - std::cos(std::numbers::pi / 4.0));

TEST(RangeTiltCorrectionTest, GivenBeamPitchedFortyFiveDegreesByTheMountThenOnlyTheBeamCorrectionRemovesTheError) {
  EXPECT_NEAR(kUncorrectedErrorM, 11.713, 1e-3);
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kNone, 45.0, 0.0, kHeightM) - kHeightM, kUncorrectedErrorM, 1e-4);
  // The body correction sees a level body and leaves the mount's 45 degrees in.
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kBody, 45.0, 0.0, kHeightM) - kHeightM, kUncorrectedErrorM, 1e-4);
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kBeam, 45.0, 0.0, kHeightM) - kHeightM, 0.0, 1e-4);
}

TEST(RangeTiltCorrectionTest, GivenBodyPitchedFortyFiveDegreesThenBodyAndBeamCorrectionsAgreeAndNoneErrs) {
  const double pitch = std::numbers::pi / 4.0;
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kNone, 0.0, pitch, kHeightM) - kHeightM, kUncorrectedErrorM, 1e-4);
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kBody, 0.0, pitch, kHeightM) - kHeightM, 0.0, 1e-4);
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kBeam, 0.0, pitch, kHeightM) - kHeightM, 0.0, 1e-4);
}

TEST(RangeTiltCorrectionTest, GivenMountPitchAgainstBodyPitchThenTheBeamCorrectionUsesTheirSum) {
  // Body pitched 20 degrees nose up (negative FLU pitch) plus a 25 degree forward mount: the beam is 45 degrees
  // off the vertical, and the body correction takes only the body's 20 degrees out.
  const double pitch = -20.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kBeam, 25.0, pitch, kHeightM) - kHeightM, 0.0, 1e-4);
  EXPECT_NEAR(CorrectedHeight(RangeTiltCorrection::kBody, 25.0, pitch, kHeightM), kSlantM * std::cos(pitch), 1e-4);
}

}  // namespace
}  // namespace ridgeline::gnc
