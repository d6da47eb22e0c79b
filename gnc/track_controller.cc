#include "gnc/track_controller.h"

#include <algorithm>
#include <cmath>

namespace ridgeline::gnc {

FieldErrors TrackControllerConfig::Validate() const {
  FieldErrors errors;
  RequireNonNegative("velocity_gain_1_s", velocity_gain_1_s, &errors);
  RequireNonNegative("cross_track_gain_1_s", cross_track_gain_1_s, &errors);
  RequireInRange("max_tilt_rad", max_tilt_rad, 0.0, 1.2, &errors);
  return errors;
}

TrackController::TrackController(const TrackControllerConfig& config, double gravity_m_s2)
    : config_(config), gravity_m_s2_(gravity_m_s2) {}

Eigen::Quaterniond TrackController::Update(const Track& track, const Eigen::Vector3d& position_m,
                                           const Eigen::Vector3d& velocity_m_s) const {
  if (!(track.heading_rad == cached_heading_rad_)) {  // the heading's trigonometry, once per heading
    cached_heading_rad_ = track.heading_rad;
    along_ = Eigen::Vector2d(std::cos(track.heading_rad), std::sin(track.heading_rad));
    heading_rotation_ = Eigen::Quaterniond(Eigen::AngleAxisd(track.heading_rad, Eigen::Vector3d::UnitZ()));
  }
  const Eigen::Vector2d& along = along_;
  const Eigen::Vector2d left(-along.y(), along.x());
  const double cross_track = (position_m - track.start_m).head<2>().dot(left);
  const Eigen::Vector2d velocity_setpoint = track.speed_m_s * along - config_.cross_track_gain_1_s * cross_track * left;
  const Eigen::Vector2d acceleration = config_.velocity_gain_1_s * (velocity_setpoint - velocity_m_s.head<2>());
  const double pitch =
      std::clamp(std::atan(acceleration.dot(along) / gravity_m_s2_), -config_.max_tilt_rad, config_.max_tilt_rad);
  const double roll =
      std::clamp(-std::atan(acceleration.dot(left) / gravity_m_s2_), -config_.max_tilt_rad, config_.max_tilt_rad);
  return heading_rotation_ * Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

}  // namespace ridgeline::gnc
