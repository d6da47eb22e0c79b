#include "vehicle/vehicle_state.h"

#include <algorithm>
#include <cmath>

namespace ridgeline::vehicle {

Eigen::Vector3d EulerAngles(const Eigen::Quaterniond& attitude) {
  const Eigen::Matrix3d r = attitude.normalized().toRotationMatrix();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Quaterniond FromEulerAngles(const Eigen::Vector3d& roll_pitch_yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(roll_pitch_yaw_rad.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(roll_pitch_yaw_rad.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_pitch_yaw_rad.x(), Eigen::Vector3d::UnitX()));
}

}  // namespace ridgeline::vehicle
