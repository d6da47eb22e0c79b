#include "gnc/attitude_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace ridgeline::gnc {

FieldErrors AttitudeControllerConfig::Validate() const {
  FieldErrors errors;
  for (int axis = 0; axis < 3; ++axis) {
    const std::string index = "/" + std::to_string(axis);
    RequireNonNegative("angle_gain_1_s" + index, angle_gain_1_s[axis], &errors);
    RequireNonNegative("rate_gain_n_m_s" + index, rate_gain_n_m_s[axis], &errors);
    RequireNonNegative("rate_damping_n_m_s2" + index, rate_damping_n_m_s2[axis], &errors);
  }
  RequirePositive("rate_derivative_cutoff_hz", rate_derivative_cutoff_hz, &errors);
  RequirePositive("max_rate_rad_s", max_rate_rad_s, &errors);
  return errors;
}

AttitudeController::AttitudeController(const AttitudeControllerConfig& config) : config_(config) {}

Eigen::Vector3d AttitudeController::Update(const Eigen::Quaterniond& setpoint, const Eigen::Quaterniond& attitude,
                                           const Eigen::Vector3d& rate_rad_s, double dt_s) {
  const Eigen::Quaterniond error = attitude.conjugate() * setpoint;
  const double sign = error.w() >= 0.0 ? 1.0 : -1.0;
  const Eigen::Vector3d angle_error = 2.0 * sign * error.vec();

  if (has_previous_rate_ && dt_s > 0.0) {
    const Eigen::Vector3d raw = (rate_rad_s - previous_rate_) / dt_s;
    const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.rate_derivative_cutoff_hz * dt_s);
    filtered_rate_derivative_ += alpha * (raw - filtered_rate_derivative_);
  }
  previous_rate_ = rate_rad_s;
  has_previous_rate_ = true;

  Eigen::Vector3d torque;
  for (int axis = 0; axis < 3; ++axis) {
    const double rate_setpoint =
        std::clamp(config_.angle_gain_1_s[axis] * angle_error[axis], -config_.max_rate_rad_s, config_.max_rate_rad_s);
    torque[axis] = config_.rate_gain_n_m_s[axis] * (rate_setpoint - rate_rad_s[axis]) -
                   config_.rate_damping_n_m_s2[axis] * filtered_rate_derivative_[axis];
  }
  return torque;
}

}  // namespace ridgeline::gnc
