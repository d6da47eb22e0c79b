#include "sim/divergence_monitor.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ridgeline::sim {

namespace {

/// R(2,2) of the normalised attitude, clamped to [-1, 1]: the cosine of the tilt.
double CosTilt(const Eigen::Quaterniond& q) {
  return std::clamp(1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()) / q.squaredNorm(), -1.0, 1.0);
}

}  // namespace

const char* DivergenceReasonName(DivergenceReason reason) {
  switch (reason) {
    case DivergenceReason::kNone:
      return "";
    case DivergenceReason::kNonFinite:
      return "non_finite";
    case DivergenceReason::kMotorRunaway:
      return "motor_runaway";
    case DivergenceReason::kAngularRate:
      return "angular_rate";
    case DivergenceReason::kTilt:
      return "tilt";
  }
  return "";
}

FieldErrors DivergenceLimits::Validate() const {
  FieldErrors errors;
  if (!(std::isfinite(max_tilt_deg) && max_tilt_deg > 0.0 && max_tilt_deg <= 180.0)) {
    errors.push_back({"max_tilt_deg", "expected a number in (0, 180], found " + FormatValue(max_tilt_deg)});
  }
  RequirePositive("max_angular_rate_rad_s", max_angular_rate_rad_s, &errors);
  RequireNonNegative("max_motor_pinned_s", max_motor_pinned_s, &errors);
  return errors;
}

DivergenceMonitor::DivergenceMonitor(const DivergenceLimits& limits, const vehicle::VehicleModel& model)
    : cos_max_tilt_(std::cos(limits.max_tilt_deg * std::numbers::pi / 180.0)),
      max_rate_squared_(limits.max_angular_rate_rad_s * limits.max_angular_rate_rad_s),
      max_rate_(limits.max_angular_rate_rad_s),
      max_tilt_rad_(limits.max_tilt_deg * std::numbers::pi / 180.0),
      // Whole steps (1e-9 absorbs 0.5 / 0.001 landing just below 500).
      max_pinned_steps_(limits.max_motor_pinned_s > 0.0
                            ? static_cast<long>(std::floor(limits.max_motor_pinned_s / model.TimeStep() + 1e-9))
                            : -1),
      speed_min_rad_s_(model.motor_speed_min_rad_s),
      speed_max_rad_s_(model.motor_speed_max_rad_s) {}

DivergenceReason DivergenceMonitor::Check(const vehicle::VehicleState& state,
                                          const std::array<double, 4>& command_rad_s) {
  const DivergenceReason reason = Classify(state, command_rad_s);
  if (reason == DivergenceReason::kNone) {
    any_nominal_ = true;
    max_rate_squared_seen_ = std::max(max_rate_squared_seen_, state.angular_velocity_rad_s.squaredNorm());
    min_cos_tilt_seen_ = std::min(min_cos_tilt_seen_, CosTilt(state.attitude));
    for (const long pinned : pinned_steps_) max_pinned_seen_ = std::max(max_pinned_seen_, pinned);
    return reason;
  }
  // A non-finite state or a runaway rotor has no distance to its limit: it is at the edge.
  const double margin = std::min(0.0, Margin(state));
  min_margin_ = std::min(min_margin_, std::isnan(margin) ? 0.0 : margin);
  return reason;
}

double DivergenceMonitor::min_margin() const {
  return any_nominal_ ? std::min(min_margin_, NominalMargin()) : min_margin_;
}

double DivergenceMonitor::NominalMargin() const {
  double margin = 1.0 - std::sqrt(max_rate_squared_seen_) / max_rate_;
  margin = std::min(margin, 1.0 - std::acos(min_cos_tilt_seen_) / max_tilt_rad_);
  if (max_pinned_steps_ >= 0) {
    margin = std::min(margin, 1.0 - static_cast<double>(max_pinned_seen_) / static_cast<double>(max_pinned_steps_ + 1));
  }
  return margin;
}

double DivergenceMonitor::Margin(const vehicle::VehicleState& state) const {
  double margin = 1.0 - state.angular_velocity_rad_s.norm() / max_rate_;
  margin = std::min(margin, 1.0 - std::acos(CosTilt(state.attitude)) / max_tilt_rad_);
  if (max_pinned_steps_ >= 0) {
    for (const long pinned : pinned_steps_) {
      margin = std::min(margin, 1.0 - static_cast<double>(pinned) / static_cast<double>(max_pinned_steps_ + 1));
    }
  }
  return margin;
}

DivergenceReason DivergenceMonitor::Classify(const vehicle::VehicleState& state,
                                             const std::array<double, 4>& command_rad_s) {
  if (!(state.position_m.allFinite() && state.velocity_m_s.allFinite() && state.attitude.coeffs().allFinite() &&
        state.angular_velocity_rad_s.allFinite())) {
    return DivergenceReason::kNonFinite;
  }
  // Relative tolerance: the allocator's sqrt(clamp(w^2)) may differ from the limit in the last bit.
  const double tolerance = 1e-9 * speed_max_rad_s_;
  for (std::size_t i = 0; i < command_rad_s.size(); ++i) {
    if (!std::isfinite(command_rad_s[i]) || !std::isfinite(state.motor_speed_rad_s[i]) ||
        state.motor_speed_rad_s[i] > speed_max_rad_s_ + tolerance) {
      return DivergenceReason::kMotorRunaway;
    }
    const bool pinned =
        command_rad_s[i] >= speed_max_rad_s_ - tolerance || command_rad_s[i] <= speed_min_rad_s_ + tolerance;
    pinned_steps_[i] = pinned ? pinned_steps_[i] + 1 : 0;
    if (max_pinned_steps_ >= 0 && pinned_steps_[i] > max_pinned_steps_) return DivergenceReason::kMotorRunaway;
  }
  if (state.angular_velocity_rad_s.squaredNorm() > max_rate_squared_) return DivergenceReason::kAngularRate;
  const Eigen::Quaterniond& q = state.attitude;
  const double norm_squared = q.squaredNorm();
  // R(2,2) of the normalised quaternion: 1 - 2 (x^2 + y^2) / |q|^2.
  const double cos_tilt = 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()) / norm_squared;
  if (cos_tilt < cos_max_tilt_) return DivergenceReason::kTilt;
  return DivergenceReason::kNone;
}

}  // namespace ridgeline::sim
