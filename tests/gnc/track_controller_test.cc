#include "gnc/track_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ridgeline::gnc {
namespace {

constexpr double kGravity = 9.81;

struct Euler {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

// Z-Y-X Euler angles of a body -> world rotation (vehicle_model.h), read off the matrix.
Euler ZyxAngles(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return Euler{std::atan2(r(2, 1), r(2, 2)), -std::asin(r(2, 0)), std::atan2(r(1, 0), r(0, 0))};
}

// The horizontal acceleration a level-holding thrust along body z makes: g (u_x, u_y) / u_z.
Eigen::Vector2d ThrustAcceleration(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d u = q * Eigen::Vector3d::UnitZ();
  return kGravity * u.head<2>() / u.z();
}

Track MakeTrack(double heading_rad) {
  Track track;
  track.start_m = Eigen::Vector3d(3.0, -2.0, 1.5);
  track.heading_rad = heading_rad;
  track.speed_m_s = 0.8;
  return track;
}

Eigen::Vector2d AlongUnit(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }
Eigen::Vector2d LeftUnit(double heading_rad) { return {-std::sin(heading_rad), std::cos(heading_rad)}; }

Eigen::Vector3d Planar(const Eigen::Vector2d& xy, double z) { return {xy.x(), xy.y(), z}; }

bool HasPath(const FieldErrors& errors, const std::string& path) {
  for (const FieldError& error : errors) {
    if (error.path == path) return true;
  }
  return false;
}

// Catches a wrong yaw (heading sign, radians/degrees) or a spurious tilt when on the track at speed.
TEST(TrackControllerTest, GivenZeroErrorThenLevelWithYawOnTrackHeading) {
  const TrackControllerConfig config;
  const TrackController controller(config, kGravity);
  for (const double heading : {0.0, 0.7, -2.5}) {
    const Track track = MakeTrack(heading);
    // Anywhere along the track, at any height and climb rate: no along-track position loop, no vertical term.
    const Eigen::Vector3d position = track.start_m + Planar(4.0 * AlongUnit(heading), 0.9);
    const Eigen::Vector3d velocity = Planar(track.speed_m_s * AlongUnit(heading), -0.3);
    const Eigen::Quaterniond q = controller.Update(track, position, velocity);
    EXPECT_NEAR((q * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12) << heading;
    EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()))), 0.0, 1e-12)
        << heading;
  }
}

// Catches a pitch sign error (braking when slow), a wrong K_v or the along axis taken off the wrong heading:
// too slow by dv, the thrust tilts forward and makes a = K_v dv along the track.
TEST(TrackControllerTest, GivenTooSlowAlongTrackThenPitchesForwardByTheVelocityLaw) {
  TrackControllerConfig config;
  config.velocity_gain_1_s = 1.5;
  const TrackController controller(config, kGravity);
  const double heading = 0.7, slow_by = 0.2;
  const Track track = MakeTrack(heading);
  const Eigen::Vector3d velocity = Planar((track.speed_m_s - slow_by) * AlongUnit(heading), 0.0);
  const Eigen::Quaterniond q = controller.Update(track, track.start_m, velocity);
  const Eigen::Vector2d expected = config.velocity_gain_1_s * slow_by * AlongUnit(heading);
  EXPECT_NEAR((ThrustAcceleration(q) - expected).norm(), 0.0, 1e-12);
  const Euler euler = ZyxAngles(q);
  EXPECT_NEAR(euler.pitch, std::atan(config.velocity_gain_1_s * slow_by / kGravity), 1e-12);  // nose down: > 0
  EXPECT_NEAR(euler.roll, 0.0, 1e-12);
  EXPECT_NEAR(euler.yaw, heading, 1e-12);
}

// Catches a cross-track sign error (steering away from the track), a wrong K_xt, or left/right swapped:
// d metres left of the track, the thrust tilts right and makes a = -K_v K_xt d n.
TEST(TrackControllerTest, GivenLeftOfTrackThenRollsRightByTheCrossTrackLaw) {
  TrackControllerConfig config;
  config.velocity_gain_1_s = 1.2;
  config.cross_track_gain_1_s = 0.4;
  const TrackController controller(config, kGravity);
  const double heading = -2.5, left_by = 0.3;
  const Track track = MakeTrack(heading);
  const Eigen::Vector3d position = track.start_m + Planar(2.0 * AlongUnit(heading) + left_by * LeftUnit(heading), 0.0);
  const Eigen::Vector3d velocity = Planar(track.speed_m_s * AlongUnit(heading), 0.0);
  const Eigen::Quaterniond q = controller.Update(track, position, velocity);
  const double lateral = -config.velocity_gain_1_s * config.cross_track_gain_1_s * left_by;
  EXPECT_NEAR((ThrustAcceleration(q) - lateral * LeftUnit(heading)).norm(), 0.0, 1e-12);
  const Euler euler = ZyxAngles(q);
  EXPECT_NEAR(euler.roll, -std::atan(lateral / kGravity), 1e-12);  // right wing down: roll > 0
  EXPECT_GT(euler.roll, 0.0);
  EXPECT_NEAR(euler.pitch, 0.0, 1e-12);
  EXPECT_NEAR(euler.yaw, heading, 1e-12);
}

// Catches a sideways-velocity term of the wrong sign: drifting left at v_l, a = -K_v v_l n.
TEST(TrackControllerTest, GivenSidewaysDriftOnTrackThenAcceleratesAgainstTheDrift) {
  const TrackControllerConfig config;
  const TrackController controller(config, kGravity);
  const double heading = 1.2, drift = 0.25;
  const Track track = MakeTrack(heading);
  const Eigen::Vector3d velocity = Planar(track.speed_m_s * AlongUnit(heading) + drift * LeftUnit(heading), 0.0);
  const Eigen::Quaterniond q = controller.Update(track, track.start_m, velocity);
  EXPECT_NEAR((ThrustAcceleration(q) + config.velocity_gain_1_s * drift * LeftUnit(heading)).norm(), 0.0, 1e-12);
}

// Catches a composition-order bug (roll applied before pitch, or about world axes): with both errors
// the Z-Y-X angles are exactly pitch = atan(a_f / g), roll = -atan(a_l / g), yaw = heading.
TEST(TrackControllerTest, GivenAlongAndCrossTrackErrorsThenZyxAnglesAreTheDocumentedLaw) {
  TrackControllerConfig config;
  config.velocity_gain_1_s = 0.9;
  config.cross_track_gain_1_s = 0.6;
  const TrackController controller(config, kGravity);
  const double heading = 2.1;
  const Track track = MakeTrack(heading);
  const double left_by = -0.5, along_velocity = 1.3, left_velocity = 0.1;
  const Eigen::Vector3d position = track.start_m + Planar(left_by * LeftUnit(heading), 0.0);
  const Eigen::Vector3d velocity = Planar(along_velocity * AlongUnit(heading) + left_velocity * LeftUnit(heading), 0.2);
  const double a_forward = config.velocity_gain_1_s * (track.speed_m_s - along_velocity);
  const double a_left = config.velocity_gain_1_s * (-config.cross_track_gain_1_s * left_by - left_velocity);
  const Euler euler = ZyxAngles(controller.Update(track, position, velocity));
  EXPECT_NEAR(euler.pitch, std::atan(a_forward / kGravity), 1e-12);
  EXPECT_NEAR(euler.roll, -std::atan(a_left / kGravity), 1e-12);
  EXPECT_NEAR(euler.yaw, heading, 1e-12);
}

// Catches a missing or one-sided tilt limit on pitch or roll.
TEST(TrackControllerTest, GivenLargeErrorsThenRollAndPitchClampedToMaxTilt) {
  TrackControllerConfig config;
  config.max_tilt_rad = 0.3;
  const TrackController controller(config, kGravity);
  const double heading = 0.4;
  const Track track = MakeTrack(heading);
  for (const double sign : {1.0, -1.0}) {
    // 20 m off the track and 10 m/s off the speed: a of 10 m/s^2 and more, atan(a / g) > 0.79 rad.
    const Eigen::Vector3d position = track.start_m + Planar(sign * 20.0 * LeftUnit(heading), 0.0);
    const Eigen::Vector3d velocity = Planar((track.speed_m_s - sign * 10.0) * AlongUnit(heading), 0.0);
    const Euler euler = ZyxAngles(controller.Update(track, position, velocity));
    EXPECT_NEAR(euler.pitch, sign * config.max_tilt_rad, 1e-12);
    EXPECT_NEAR(euler.roll, sign * config.max_tilt_rad, 1e-12);
    EXPECT_NEAR(euler.yaw, heading, 1e-12);
  }
}

// Catches a stale heading cache: a second track with another heading must be flown on its own heading.
TEST(TrackControllerTest, GivenHeadingChangeBetweenCallsThenNewHeadingFlown) {
  const TrackControllerConfig config;
  const TrackController controller(config, kGravity);
  const Track first = MakeTrack(0.3);
  controller.Update(first, first.start_m, Planar(first.speed_m_s * AlongUnit(0.3), 0.0));
  const double heading = -1.1;
  const Track second = MakeTrack(heading);
  const Eigen::Vector3d velocity = Planar(0.5 * second.speed_m_s * AlongUnit(heading), 0.0);
  const Eigen::Quaterniond q = controller.Update(second, second.start_m, velocity);
  EXPECT_NEAR(ZyxAngles(q).yaw, heading, 1e-12);
  const Eigen::Vector2d expected = config.velocity_gain_1_s * 0.5 * second.speed_m_s * AlongUnit(heading);
  EXPECT_NEAR((ThrustAcceleration(q) - expected).norm(), 0.0, 1e-12);
}

// Catches Validate() letting through negative gains or a tilt limit past 1.2 rad.
TEST(TrackControllerTest, GivenNegativeGainsOrTiltPastLimitWhenValidateThenEachFieldNamed) {
  EXPECT_TRUE(TrackControllerConfig{}.Validate().empty());
  TrackControllerConfig config;
  config.velocity_gain_1_s = -1.0;
  config.cross_track_gain_1_s = -0.5;
  config.max_tilt_rad = 1.3;
  const FieldErrors errors = config.Validate();
  EXPECT_EQ(errors.size(), 3U);
  EXPECT_TRUE(HasPath(errors, "velocity_gain_1_s"));
  EXPECT_TRUE(HasPath(errors, "cross_track_gain_1_s"));
  EXPECT_TRUE(HasPath(errors, "max_tilt_rad"));
  config = TrackControllerConfig{};
  config.max_tilt_rad = -0.1;
  EXPECT_TRUE(HasPath(config.Validate(), "max_tilt_rad"));
}

}  // namespace
}  // namespace ridgeline::gnc
