#include "gnc/control_allocator.h"

#include <algorithm>
#include <cmath>

#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::gnc {

FieldErrors MixerConfig::Validate() const {
  FieldErrors errors;
  if (saturation_priority != "clip" && saturation_priority != "thrust" && saturation_priority != "attitude") {
    errors.push_back({"saturation_priority",
                      "expected \"clip\", \"thrust\" or \"attitude\", found \"" + saturation_priority + "\""});
  }
  return errors;
}

SaturationPriority MixerConfig::Priority() const {
  if (saturation_priority == "thrust") return SaturationPriority::kThrust;
  if (saturation_priority == "attitude") return SaturationPriority::kAttitude;
  return SaturationPriority::kClip;
}

ControlAllocator::ControlAllocator(const vehicle::VehicleModel& model, SaturationPriority priority)
    : inverse_allocation_(vehicle::AllocationMatrix(model).inverse()),
      min_squared_(model.motor_speed_min_rad_s * model.motor_speed_min_rad_s),
      max_squared_(model.motor_speed_max_rad_s * model.motor_speed_max_rad_s),
      priority_(priority) {}

AllocationResult ControlAllocator::Allocate(double thrust_n, const Eigen::Vector3d& torque_n_m) const {
  const Eigen::Vector4d collective = inverse_allocation_ * Eigen::Vector4d(thrust_n, 0.0, 0.0, 0.0);
  const Eigen::Vector4d differential =
      inverse_allocation_ * Eigen::Vector4d(0.0, torque_n_m.x(), torque_n_m.y(), torque_n_m.z());
  Eigen::Vector4d squared = collective + differential;
  AllocationResult result;
  const bool out_of_band = squared.maxCoeff() > max_squared_ || squared.minCoeff() < min_squared_;
  if (out_of_band && priority_ == SaturationPriority::kThrust) {
    // Keep the collective c (all entries of `collective` are equal); scale d.
    const double c = std::clamp(collective[0], min_squared_, max_squared_);
    double alpha = 1.0;
    for (int i = 0; i < 4; ++i) {
      if (differential[i] > 0.0) alpha = std::min(alpha, (max_squared_ - c) / differential[i]);
      if (differential[i] < 0.0) alpha = std::min(alpha, (min_squared_ - c) / differential[i]);
    }
    alpha = std::max(alpha, 0.0);
    squared = Eigen::Vector4d::Constant(c) + alpha * differential;
    result.torque_scale = alpha;
  } else if (out_of_band && priority_ == SaturationPriority::kAttitude) {
    const double spread = differential.maxCoeff() - differential.minCoeff();
    const double band = max_squared_ - min_squared_;
    Eigen::Vector4d d = differential;
    if (spread > band) {
      d *= band / spread;
      result.torque_scale = band / spread;
    }
    // Shift the collective into [min - min(d), max - max(d)].
    const double c = std::clamp(collective[0], min_squared_ - d.minCoeff(), max_squared_ - d.maxCoeff());
    squared = Eigen::Vector4d::Constant(c) + d;
  }
  for (int i = 0; i < 4; ++i) {
    const double clamped = std::clamp(squared[i], min_squared_, max_squared_);
    // Within rounding of a limit after desaturation counts as at the limit.
    result.saturated = result.saturated || out_of_band;
    result.motor_speed_command_rad_s[i] = std::sqrt(clamped);
  }
  return result;
}

}  // namespace ridgeline::gnc
