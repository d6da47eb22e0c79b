#pragma once
/// @file
/// Horizontal guidance and velocity control (Fig. 4's position -> velocity ->
/// attitude): fly a straight track at constant ground speed.
///
/// With along-track unit t (heading psi_0 from world x toward y) and
/// cross-track unit n = e_z x t:
///   v_set = V t - K_xt d n,         d = (p - p_start) . n
///   a_set = K_v (v_set - v_xy)
///   pitch = atan(a_f / g), roll = -atan(a_l / g), yaw = psi_0
/// with a_f, a_l the forward and left components of a_set in the heading
/// frame (frames of vehicle_model.h), tilt clamped to max_tilt_rad.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

#include "core/field_error.h"

namespace ridgeline::gnc {

struct TrackControllerConfig {
  double velocity_gain_1_s = 1.0;     ///< K_v [1/s].
  double cross_track_gain_1_s = 0.5;  ///< K_xt [1/s].
  double max_tilt_rad = 0.35;         ///< Limit on roll and pitch setpoints [rad].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("velocity_gain_1_s", velocity_gain_1_s);
    visitor.Optional("cross_track_gain_1_s", cross_track_gain_1_s);
    visitor.Optional("max_tilt_rad", max_tilt_rad);
  }
  FieldErrors Validate() const;
};

/// The straight, constant-speed track to fly.
struct Track {
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();  ///< Start point, world ENU [m].
  double heading_rad = 0.0;                           ///< Track direction from world +x toward +y [rad].
  double speed_m_s = 0.5;                             ///< Ground speed along the track [m/s].
};

/// Not thread-safe (it caches the track heading's trigonometry): one per flight.
class TrackController {
 public:
  TrackController(const TrackControllerConfig& config, double gravity_m_s2);

  /// Attitude setpoint (body -> world) for position `position_m` and
  /// velocity `velocity_m_s`, world ENU.
  Eigen::Quaterniond Update(const Track& track, const Eigen::Vector3d& position_m,
                            const Eigen::Vector3d& velocity_m_s) const;

 private:
  TrackControllerConfig config_;
  double gravity_m_s2_;
  mutable double cached_heading_rad_ = std::numeric_limits<double>::quiet_NaN();  ///< Heading of along_ [rad].
  mutable Eigen::Vector2d along_ = Eigen::Vector2d::UnitX();                      ///< Along-track unit, world xy.
  mutable Eigen::Quaterniond heading_rotation_ = Eigen::Quaterniond::Identity();  ///< Yaw by the heading.
};

}  // namespace ridgeline::gnc
