#include "gnc/navigation_filter_core.h"

#include <algorithm>
#include <cmath>

namespace ridgeline::gnc {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// Exp of a small rotation vector (second-order series, normalised by the caller).
Eigen::Quaterniond SmallRotation(const Eigen::Vector3d& rotation_rad) {
  const double angle2 = rotation_rad.squaredNorm();
  const Eigen::Vector3d vec = 0.5 * (1.0 - angle2 / 24.0) * rotation_rad;
  return Eigen::Quaterniond(1.0 - angle2 / 8.0, vec.x(), vec.y(), vec.z());
}

}  // namespace

FieldErrors NavigationFilterCoreConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("accel_noise_m_s2_sqrt_hz", accel_noise_m_s2_sqrt_hz, &errors);
  RequireNonNegative("accel_bias_noise_m_s3_sqrt_hz", accel_bias_noise_m_s3_sqrt_hz, &errors);
  RequirePositive("gyro_noise_rad_s_sqrt_hz", gyro_noise_rad_s_sqrt_hz, &errors);
  RequireNonNegative("gyro_bias_noise_rad_s2_sqrt_hz", gyro_bias_noise_rad_s2_sqrt_hz, &errors);
  RequirePositive("initial_bias_std_m_s2", initial_bias_std_m_s2, &errors);
  RequirePositive("initial_gyro_bias_std_rad_s", initial_gyro_bias_std_rad_s, &errors);
  RequirePositive("initial_altitude_std_m", initial_altitude_std_m, &errors);
  RequirePositive("initial_velocity_std_m_s", initial_velocity_std_m_s, &errors);
  RequirePositive("initial_position_std_m", initial_position_std_m, &errors);
  RequirePositive("initial_tilt_std_rad", initial_tilt_std_rad, &errors);
  RequirePositive("initial_heading_std_rad", initial_heading_std_rad, &errors);
  RequireInRange("covariance_rate_hz", covariance_rate_hz, 1.0, 100000.0, &errors);
  RequirePositive("terrain_noise_m_sqrt_s", terrain_noise_m_sqrt_s, &errors);
  RequireNonNegative("terrain_gradient", terrain_gradient, &errors);
  return errors;
}

NavigationFilterCore::NavigationFilterCore(const NavigationFilterCoreConfig& config, double gravity_m_s2)
    : config_(config), gravity_m_s2_(gravity_m_s2), covariance_period_s_(1.0 / config.covariance_rate_hz) {
  const double tilt2 = config.initial_tilt_std_rad * config.initial_tilt_std_rad;
  const double unknown2 = config.initial_altitude_std_m * config.initial_altitude_std_m;
  for (int axis = 0; axis < 3; ++axis) {
    P_(kAttitude + axis, kAttitude + axis) = axis < 2 ? tilt2 : 1.0;  // yaw unknown until the magnetometer
    P_(kVelocity + axis, kVelocity + axis) = config.initial_velocity_std_m_s * config.initial_velocity_std_m_s;
    P_(kPosition + axis, kPosition + axis) = unknown2;
    P_(kGyroBias + axis, kGyroBias + axis) = config.initial_gyro_bias_std_rad_s * config.initial_gyro_bias_std_rad_s;
    P_(kAccelBias + axis, kAccelBias + axis) = config.initial_bias_std_m_s2 * config.initial_bias_std_m_s2;
  }
  P_(kTerrain, kTerrain) = unknown2;
}

void NavigationFilterCore::InitialiseNavigation(const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_m_s,
                                                const Eigen::Quaterniond& attitude) {
  attitude_ = attitude.normalized();
  rotation_ = attitude_.toRotationMatrix();
  velocity_ = velocity_m_s;
  position_ = position_m;
  const double tilt2 = config_.initial_tilt_std_rad * config_.initial_tilt_std_rad;
  const double position2 = config_.initial_position_std_m * config_.initial_position_std_m;
  P_.setZero();
  for (int axis = 0; axis < 3; ++axis) {
    P_(kAttitude + axis, kAttitude + axis) =
        axis < 2 ? tilt2 : config_.initial_heading_std_rad * config_.initial_heading_std_rad;
    P_(kVelocity + axis, kVelocity + axis) = config_.initial_velocity_std_m_s * config_.initial_velocity_std_m_s;
    P_(kPosition + axis, kPosition + axis) = position2;
    P_(kGyroBias + axis, kGyroBias + axis) = config_.initial_gyro_bias_std_rad_s * config_.initial_gyro_bias_std_rad_s;
    P_(kAccelBias + axis, kAccelBias + axis) = config_.initial_bias_std_m_s2 * config_.initial_bias_std_m_s2;
  }
  P_(kTerrain, kTerrain) = position2;
  attitude_initialised_ = heading_aligned_ = horizontal_aided_ = altitude_aided_ = true;
  terrain_initialised_ = false;
}

void NavigationFilterCore::ResetVertical(double altitude_m, double altitude_std_m, double velocity_m_s,
                                         double velocity_std_m_s) {
  position_.z() = altitude_m;
  velocity_.z() = velocity_m_s;
  P_.row(kZ).setZero();
  P_.col(kZ).setZero();
  P_.row(kVz).setZero();
  P_.col(kVz).setZero();
  P_(kZ, kZ) = altitude_std_m * altitude_std_m;
  P_(kVz, kVz) = velocity_std_m_s * velocity_std_m_s;
  altitude_aided_ = true;
}

void NavigationFilterCore::Predict(const vehicle::ImuSample& imu, double dt_s) {
  if (!attitude_initialised_) {
    // Levelling: roll and pitch from the specific force (at rest or in
    // unaccelerated flight it is gravity's reaction); yaw waits for the magnetometer.
    const Eigen::Vector3d& f = imu.specific_force_m_s2;
    const double roll = std::atan2(f.y(), f.z());
    const double pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
    attitude_ = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    rotation_ = attitude_.toRotationMatrix();
    attitude_initialised_ = true;
  }
  const Eigen::Vector3d rate = imu.angular_velocity_rad_s - gyro_bias_;
  const Eigen::Vector3d force = imu.specific_force_m_s2 - accel_bias_;
  const Eigen::Vector3d delta_angle = rate * dt_s;
  // Specific force at mid-interval: R (f + dtheta x f / 2).
  const Eigen::Vector3d force_world = rotation_ * (force + 0.5 * delta_angle.cross(force));
  attitude_ = attitude_ * SmallRotation(delta_angle);
  attitude_.normalize();
  rotation_ = attitude_.toRotationMatrix();
  Eigen::Vector3d acceleration = force_world;
  acceleration.z() -= gravity_m_s2_;
  position_ += (velocity_ + 0.5 * dt_s * acceleration) * dt_s;
  velocity_ += acceleration * dt_s;
  accumulated_dt_s_ += dt_s;
  accumulated_delta_velocity_ += force_world * dt_s;
  time_s_ = imu.time_s;
  last_rate_ = rate;
  last_acceleration_ = acceleration;

  history_head_ = (history_head_ + 1) % kHistorySamples;
  history_count_ = std::min(history_count_ + 1, kHistorySamples);
  HistoryEntry& entry = history_[static_cast<std::size_t>(history_head_)];
  entry.time_s = imu.time_s;
  entry.position_m = position_ - position_correction_;
  entry.velocity_m_s = velocity_ - velocity_correction_;

  if (accumulated_dt_s_ >= covariance_period_s_ - 1e-9) PredictCovariance();
}

void NavigationFilterCore::PredictCovariance() {
  // Over the accumulated interval T and world specific-force increment dV:
  // F = I + G with G_theta,bg = -R T, G_v,theta = -[dV]x, G_v,ba = -R T,
  // G_p,v = I T; P <- F P F^T + Q.
  const double t = accumulated_dt_s_;
  const Eigen::Matrix3d rt = -t * rotation_;
  const Eigen::Matrix3d dv_skew = -Skew(accumulated_delta_velocity_);
  // F = I + G: A = F P, then P = A F^T = A + A G^T, block-sparse.
  const Matrix a = [&] {
    Matrix fp = P_;
    fp.middleRows<3>(kAttitude).noalias() += rt * P_.middleRows<3>(kGyroBias);
    fp.middleRows<3>(kVelocity).noalias() += dv_skew * P_.middleRows<3>(kAttitude);
    fp.middleRows<3>(kVelocity).noalias() += rt * P_.middleRows<3>(kAccelBias);
    fp.middleRows<3>(kPosition).noalias() += t * P_.middleRows<3>(kVelocity);
    return fp;
  }();
  P_ = a;
  P_.middleCols<3>(kAttitude).noalias() += a.middleCols<3>(kGyroBias) * rt.transpose();
  P_.middleCols<3>(kVelocity).noalias() += a.middleCols<3>(kAttitude) * dv_skew.transpose();
  P_.middleCols<3>(kVelocity).noalias() += a.middleCols<3>(kAccelBias) * rt.transpose();
  P_.middleCols<3>(kPosition).noalias() += t * a.middleCols<3>(kVelocity);
  // Process noise Q = diag(q_g^2 T, q_a^2 T (with the exact p-v terms
  // q_a^2 T^3/3, q_a^2 T^2/2), q_bg^2 T, q_ba^2 T, q_t^2 T + (T grad |v_xy|)^2),
  // the last PX4's terrain gradient term.
  const double qg = config_.gyro_noise_rad_s_sqrt_hz * config_.gyro_noise_rad_s_sqrt_hz * t;
  const double qa = config_.accel_noise_m_s2_sqrt_hz * config_.accel_noise_m_s2_sqrt_hz;
  const double qbg = config_.gyro_bias_noise_rad_s2_sqrt_hz * config_.gyro_bias_noise_rad_s2_sqrt_hz * t;
  const double qba = config_.accel_bias_noise_m_s3_sqrt_hz * config_.accel_bias_noise_m_s3_sqrt_hz * t;
  for (int axis = 0; axis < 3; ++axis) {
    P_(kAttitude + axis, kAttitude + axis) += qg;
    P_(kVelocity + axis, kVelocity + axis) += qa * t;
    P_(kPosition + axis, kPosition + axis) += qa * t * t * t / 3.0;
    P_(kPosition + axis, kVelocity + axis) += qa * t * t / 2.0;
    P_(kVelocity + axis, kPosition + axis) += qa * t * t / 2.0;
    P_(kGyroBias + axis, kGyroBias + axis) += qbg;
    P_(kAccelBias + axis, kAccelBias + axis) += qba;
  }
  const double gradient_term = t * config_.terrain_gradient * velocity_.head<2>().norm();
  P_(kTerrain, kTerrain) +=
      config_.terrain_noise_m_sqrt_s * config_.terrain_noise_m_sqrt_s * t + gradient_term * gradient_term;
  P_ = (0.5 * (P_ + P_.transpose())).eval();
  accumulated_dt_s_ = 0.0;
  accumulated_delta_velocity_.setZero();
}

bool NavigationFilterCore::FuseScalar(const Vector& ph, double hph, double innovation, double r, double gate_sigma,
                                      AidSourceStatus* status) {
  const double s = hph + r;
  const double test_ratio = innovation * innovation / (gate_sigma * gate_sigma * s);
  const bool rejected = !(test_ratio <= 1.0);
  if (status != nullptr) {
    status->innovation = innovation;
    status->innovation_variance = s;
    status->test_ratio = test_ratio;
    status->rejected = rejected;
    ++(rejected ? status->rejected_count : status->fused_count);
  }
  if (rejected) return false;
  Inject(ph * (innovation / s));
  // P - K S K^T with K = P H^T / S (symmetric by construction).
  P_.noalias() -= (ph / s) * ph.transpose();
  return true;
}

void NavigationFilterCore::Inject(const Vector& dx) {
  attitude_ = SmallRotation(dx.segment<3>(kAttitude)) * attitude_;
  attitude_.normalize();
  rotation_ = attitude_.toRotationMatrix();
  velocity_ += dx.segment<3>(kVelocity);
  velocity_correction_ += dx.segment<3>(kVelocity);
  position_ += dx.segment<3>(kPosition);
  position_correction_ += dx.segment<3>(kPosition);
  gyro_bias_ += dx.segment<3>(kGyroBias);
  accel_bias_ += dx.segment<3>(kAccelBias);
  terrain_ += dx[kTerrain];
}

bool NavigationFilterCore::StateAt(double time_s, Eigen::Vector3d* position_m, Eigen::Vector3d* velocity_m_s) const {
  if (history_count_ == 0) return false;
  int newer = history_head_;
  const HistoryEntry& newest = history_[static_cast<std::size_t>(newer)];
  if (time_s >= newest.time_s) {
    *position_m = newest.position_m;
    *velocity_m_s = newest.velocity_m_s;
    return true;
  }
  for (int i = 1; i < history_count_; ++i) {
    const int older = (history_head_ - i + kHistorySamples) % kHistorySamples;
    const HistoryEntry& a = history_[static_cast<std::size_t>(older)];
    if (a.time_s <= time_s) {
      const HistoryEntry& b = history_[static_cast<std::size_t>(newer)];
      const double w = (time_s - a.time_s) / (b.time_s - a.time_s);
      *position_m = a.position_m + w * (b.position_m - a.position_m);
      *velocity_m_s = a.velocity_m_s + w * (b.velocity_m_s - a.velocity_m_s);
      return true;
    }
    newer = older;
  }
  return false;
}

void NavigationFilterCore::SetAttitude(const Eigen::Quaterniond& attitude) {
  attitude_ = attitude;
  attitude_.normalize();
  rotation_ = attitude_.toRotationMatrix();
}

}  // namespace ridgeline::gnc
