#include "gnc/navigation_ekf.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ridgeline::gnc {
namespace {

constexpr int kZ = NavigationEkf::kPosition + 2;    // p_z in the error state
constexpr int kVz = NavigationEkf::kVelocity + 2;   // v_z
constexpr int kYaw = NavigationEkf::kAttitude + 2;  // dtheta_z (world)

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

double WrapPi(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

}  // namespace

FieldErrors NavigationEkfConfig::Validate() const {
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
  RequirePositive("range_noise_std_m", range_noise_std_m, &errors);
  RequireNonNegative("range_resolution_m", range_resolution_m, &errors);
  RequireNonNegative("range_scale_error", range_scale_error, &errors);
  RequirePositive("range_gate_sigma", range_gate_sigma, &errors);
  RequireNonNegative("min_range_m", min_range_m, &errors);
  RequirePositive("max_range_m", max_range_m, &errors);
  RequireInRange("max_tilt_deg", max_tilt_deg, 0.0, 89.0, &errors);
  if (terrain_reset_samples < 1) {
    errors.push_back({"terrain_reset_samples", "expected >= 1, found " + std::to_string(terrain_reset_samples)});
  }
  RequirePositive("terrain_reset_spread_m", terrain_reset_spread_m, &errors);
  RequirePositive("kinematic_gate_sigma", kinematic_gate_sigma, &errors);
  if (stuck_samples < 2) {
    errors.push_back({"stuck_samples", "expected >= 2, found " + std::to_string(stuck_samples)});
  }
  RequirePositive("stuck_motion_m", stuck_motion_m, &errors);
  RequirePositive("barometer_noise_std_m", barometer_noise_std_m, &errors);
  RequirePositive("barometer_gate_sigma", barometer_gate_sigma, &errors);
  RequirePositive("gnss_gate_sigma", gnss_gate_sigma, &errors);
  RequirePositive("heading_noise_rad", heading_noise_rad, &errors);
  RequirePositive("heading_gate_sigma", heading_gate_sigma, &errors);
  RequireInRange("magnetic_declination_deg", magnetic_declination_deg, -180.0, 180.0, &errors);
  RequirePositive("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz, &errors);
  return errors;
}

NavigationEkf::NavigationEkf(const NavigationEkfConfig& config, double gravity_m_s2)
    : config_(config),
      gravity_m_s2_(gravity_m_s2),
      min_cos_tilt_(std::cos(config.max_tilt_deg * std::numbers::pi / 180.0)),
      covariance_period_s_(1.0 / config.covariance_rate_hz) {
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
  Publish();
}

void NavigationEkf::InitialiseNavigation(const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_m_s,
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
  Publish();
}

void NavigationEkf::ResetVertical(double altitude_m, double altitude_std_m, double velocity_m_s,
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
  Publish();
}

void NavigationEkf::Predict(const vehicle::ImuSample& imu, double dt_s) {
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
  if (dt_s != filter_alpha_dt_s_) {  // the IMU interval is constant: one exp per flight, not per sample
    filter_alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.acceleration_filter_cutoff_hz * dt_s);
    filter_alpha_dt_s_ = dt_s;
  }
  last_acceleration_m_s2_ += filter_alpha_ * (acceleration.z() - last_acceleration_m_s2_);

  history_head_ = (history_head_ + 1) % kHistorySamples;
  history_count_ = std::min(history_count_ + 1, kHistorySamples);
  HistoryEntry& entry = history_[static_cast<std::size_t>(history_head_)];
  entry.time_s = imu.time_s;
  entry.position_m = position_ - position_correction_;
  entry.velocity_m_s = velocity_ - velocity_correction_;

  if (accumulated_dt_s_ >= covariance_period_s_ - 1e-9) PredictCovariance();
  Publish();
}

void NavigationEkf::PredictCovariance() {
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
  // Process noise: gyro and accelerometer white noise (the latter with its
  // exact position terms), bias and terrain random walks, PX4's terrain
  // gradient term.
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

bool NavigationEkf::FuseScalar(const Vector& ph, double hph, double innovation, double r, double gate_sigma,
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

void NavigationEkf::Inject(const Vector& dx) {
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

void NavigationEkf::ResetTerrain(double height_m, double range_variance) {
  // t = z - h: Var(t) = P_zz + R, Cov(t, x_i) = Cov(z, x_i).
  terrain_ = position_.z() - height_m;
  P_.row(kTerrain) = P_.row(kZ);
  P_.col(kTerrain) = P_.col(kZ);
  P_(kTerrain, kTerrain) = P_(kZ, kZ) + range_variance;
  terrain_initialised_ = true;
}

void NavigationEkf::FuseRange(const vehicle::RangeSample& range, double cos_tilt) {
  AidSourceStatus& status = status_.range;
  const auto reject = [&] {
    status.rejected = true;
    ++status.rejected_count;
    has_previous_range_ = false;
  };
  // Control: usable sample (valid, inside the sensor's limits, tilt)?
  if (!range.valid || range.range_m < config_.min_range_m || range.range_m >= config_.max_range_m ||
      cos_tilt < min_cos_tilt_) {
    unchanged_count_ = 0;
    reject();
    return;
  }
  // Stuck: unchanged within the resolution for stuck_samples readings while
  // the vehicle moved vertically (a frozen output; its readings agree with
  // each other and must not be taken as a terrain step).
  if (unchanged_count_ > 0 && std::abs(range.range_m - unchanged_range_m_) <= 0.5 * config_.range_resolution_m + 1e-9) {
    ++unchanged_count_;
  } else {
    unchanged_count_ = 1;
    unchanged_range_m_ = range.range_m;
    unchanged_altitude_m_ = position_.z();
  }
  if (unchanged_count_ >= config_.stuck_samples &&
      std::abs(position_.z() - unchanged_altitude_m_) > config_.stuck_motion_m) {
    ++status_.range_stuck_rejections;
    pending_rejections_ = 0;
    reject();
    return;
  }
  const double height = range.range_m * cos_tilt;
  const double r = config_.range_noise_std_m * config_.range_noise_std_m +
                   config_.range_resolution_m * config_.range_resolution_m / 12.0 +
                   std::pow(config_.range_scale_error * range.range_m, 2);
  // Kinematic consistency: range rate against the vertical velocity.
  if (has_previous_range_ && range.time_s > previous_range_time_s_) {
    const double dt = range.time_s - previous_range_time_s_;
    const double rate_innovation = (height - previous_height_m_) / dt - velocity_.z();
    const double variance = 2.0 * r / (dt * dt) + P_(kVz, kVz);
    const double ratio = std::min(10.0, rate_innovation * rate_innovation /
                                            (config_.kinematic_gate_sigma * config_.kinematic_gate_sigma * variance));
    status_.range_kinematic_test_ratio += (1.0 - std::exp(-dt / 1.0)) * (ratio - status_.range_kinematic_test_ratio);
  }
  has_previous_range_ = true;
  previous_height_m_ = height;
  previous_range_time_s_ = range.time_s;

  if (!terrain_initialised_) {
    ResetTerrain(height, r);
    ++status.fused_count;
    Publish();
    return;
  }
  // Update and fuse: h = range cos(tilt) = z - t over flat ground; a tilt
  // error dtheta moves cos(tilt) by dtheta . (b x e_z) (b = body z in the
  // world), so H = dp_z - dt - (h / cos_tilt) (b_y, -b_x, 0) . dtheta, with
  // the predicted h (the measured one would correlate H with the innovation
  // and bias the tilt).
  const double lever = std::max(0.0, position_.z() - terrain_) / cos_tilt;
  const double hx = -lever * rotation_(1, 2), hy = lever * rotation_(0, 2);
  const Vector ph = P_.col(kZ) - P_.col(kTerrain) + hx * P_.col(kAttitude) + hy * P_.col(kAttitude + 1);
  const double hph = ph[kZ] - ph[kTerrain] + hx * ph[kAttitude] + hy * ph[kAttitude + 1];
  const double innovation = height - (position_.z() - terrain_);
  if (FuseScalar(ph, hph, innovation, r, config_.range_gate_sigma, &status)) {
    pending_rejections_ = 0;
  } else {
    // Reset: consecutive agreeing rejections are a terrain step.
    if (pending_rejections_ == 0 ||
        std::max(pending_max_m_, height) - std::min(pending_min_m_, height) > config_.terrain_reset_spread_m) {
      pending_rejections_ = 0;
      pending_min_m_ = pending_max_m_ = height;
    }
    ++pending_rejections_;
    pending_min_m_ = std::min(pending_min_m_, height);
    pending_max_m_ = std::max(pending_max_m_, height);
    if (pending_rejections_ >= config_.terrain_reset_samples) {
      ResetTerrain(height, r);
      ++status_.terrain_resets;
      pending_rejections_ = 0;
    }
  }
  Publish();
}

void NavigationEkf::FuseBarometer(const vehicle::BarometerSample& sample) {
  const double r = config_.barometer_noise_std_m * config_.barometer_noise_std_m;
  if (!altitude_aided_) {
    // Reset: the first altitude aid is the reference (terrain moves with z).
    const double shift = sample.altitude_m - position_.z();
    position_.z() += shift;
    terrain_ += shift;
    altitude_aided_ = true;
  }
  FuseScalar(P_.col(kZ), P_(kZ, kZ), sample.altitude_m - position_.z(), r, config_.barometer_gate_sigma,
             &status_.barometer);
  Publish();
}

bool NavigationEkf::StateAt(double time_s, Eigen::Vector3d* position_m, Eigen::Vector3d* velocity_m_s) const {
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

void NavigationEkf::FuseGnss(const vehicle::GnssSample& sample) {
  AidSourceStatus& status = status_.gnss;
  if (!sample.valid) return;  // control: no fix
  // Reference state at the time of validity, less the corrections made since
  // it was stored (added back below, as each component fuses).
  Eigen::Vector3d stored_position = position_ - position_correction_;
  Eigen::Vector3d stored_velocity = velocity_ - velocity_correction_;
  double delay = 0.0;
  if (config_.gnss_latency_compensation) {
    if (!StateAt(sample.measured_at_s, &stored_position, &stored_velocity)) {
      status.rejected = true;  // older than the history
      ++status.rejected_count;
      return;
    }
    delay = std::max(0.0, time_s_ - sample.measured_at_s);
  }
  if (!horizontal_aided_) {
    // Reset: horizontal position and velocity to the fix, carried forward
    // by the motion since its time of validity.
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d then_position = stored_position + position_correction_;
      const Eigen::Vector3d then_velocity = stored_velocity + velocity_correction_;
      velocity_[axis] = sample.velocity_m_s[axis] + (velocity_[axis] - then_velocity[axis]);
      P_.row(kVelocity + axis).setZero();
      P_.col(kVelocity + axis).setZero();
      P_(kVelocity + axis, kVelocity + axis) = sample.speed_accuracy_m_s * sample.speed_accuracy_m_s;
      if (axis < 2) {
        position_[axis] = sample.position_m[axis] + (position_[axis] - then_position[axis]);
        P_.row(kPosition + axis).setZero();
        P_.col(kPosition + axis).setZero();
        P_(kPosition + axis, kPosition + axis) = sample.horizontal_accuracy_m * sample.horizontal_accuracy_m;
      }
    }
    horizontal_aided_ = true;
    status.rejected = false;
    ++status.fused_count;
    Publish();
    return;
  }
  // Update and fuse p_x, p_y (H = dp - delay dv) and v_x, v_y, v_z; the
  // baro is the height reference (EKF2 default), GNSS height is not fused.
  AidSourceStatus component;
  AidSourceStatus worst;
  worst.test_ratio = -1.0;
  bool all_fused = true;
  const auto fuse = [&](const Vector& ph, double hph, double innovation, double r) {
    component = AidSourceStatus{};
    all_fused = FuseScalar(ph, hph, innovation, r, config_.gnss_gate_sigma, &component) && all_fused;
    if (component.test_ratio > worst.test_ratio) worst = component;
  };
  const double r_position = sample.horizontal_accuracy_m * sample.horizontal_accuracy_m;
  for (int axis = 0; axis < 2; ++axis) {
    const int p = kPosition + axis, v = kVelocity + axis;
    const double predicted = stored_position[axis] + position_correction_[axis];
    fuse(P_.col(p) - delay * P_.col(v), P_(p, p) - 2.0 * delay * P_(p, v) + delay * delay * P_(v, v),
         sample.position_m[axis] - predicted, r_position);
  }
  const double r_velocity = sample.speed_accuracy_m_s * sample.speed_accuracy_m_s;
  for (int axis = 0; axis < 3; ++axis) {
    const int v = kVelocity + axis;
    const double predicted = stored_velocity[axis] + velocity_correction_[axis];
    fuse(P_.col(v), P_(v, v), sample.velocity_m_s[axis] - predicted, r_velocity);
  }
  status.innovation = worst.innovation;
  status.innovation_variance = worst.innovation_variance;
  status.test_ratio = worst.test_ratio;
  status.rejected = !all_fused;
  ++(all_fused ? status.fused_count : status.rejected_count);
  Publish();
}

void NavigationEkf::FuseMagnetometer(const vehicle::MagnetometerSample& sample) {
  AidSourceStatus& status = status_.magnetometer;
  // Control: the field rotated to the world by the estimate must have a
  // horizontal part to give a heading.
  if (!attitude_initialised_) return;
  const Eigen::Vector3d u = rotation_ * sample.field_body_gauss;
  const double horizontal2 = u.x() * u.x() + u.y() * u.y();
  if (!(horizontal2 > 1e-12)) {
    status.rejected = true;
    ++status.rejected_count;
    return;
  }
  // Update: heading of the field's horizontal part against magnetic north
  // (world +y turned east by the declination).
  const double expected = 0.5 * std::numbers::pi - config_.magnetic_declination_deg * std::numbers::pi / 180.0;
  const double innovation = WrapPi(expected - std::atan2(u.y(), u.x()));
  const double r = config_.heading_noise_rad * config_.heading_noise_rad;
  // d(heading)/d(dtheta) = [-u_z u_x, -u_z u_y, u_h^2] / u_h^2, with u_x, u_y
  // those of the predicted field (horizontal part along magnetic north): the
  // measured ones carry the heading noise, and an H correlated with the
  // innovation would bias the tilt.
  const double horizontal = std::sqrt(horizontal2);
  const double hx = -u.z() * std::cos(expected) / horizontal, hy = -u.z() * std::sin(expected) / horizontal;
  if (!heading_aligned_) {
    // Reset (yaw alignment): turn the attitude about world z onto the field.
    // The new yaw error is -(hx dtheta_x + hy dtheta_y) + noise: its
    // covariance follows from the tilt's.
    attitude_ = Eigen::AngleAxisd(innovation, Eigen::Vector3d::UnitZ()) * attitude_;
    attitude_.normalize();
    rotation_ = attitude_.toRotationMatrix();
    const Eigen::Matrix<double, 1, kStates> row = -hx * P_.row(kAttitude) - hy * P_.row(kAttitude + 1);
    const double variance = hx * hx * P_(kAttitude, kAttitude) + 2.0 * hx * hy * P_(kAttitude, kAttitude + 1) +
                            hy * hy * P_(kAttitude + 1, kAttitude + 1) + r;
    P_.row(kYaw) = row;
    P_.col(kYaw) = row.transpose();
    P_(kYaw, kYaw) = variance;
    heading_aligned_ = true;
    status.rejected = false;
    ++status.fused_count;
    Publish();
    return;
  }
  // Fuse.
  const Vector ph = hx * P_.col(kAttitude) + hy * P_.col(kAttitude + 1) + P_.col(kYaw);
  const double hph = hx * ph[kAttitude] + hy * ph[kAttitude + 1] + ph[kYaw];
  FuseScalar(ph, hph, innovation, r, config_.heading_gate_sigma, &status);
  Publish();
}

void NavigationEkf::Publish() {
  estimate_.height_above_ground_m = position_.z() - terrain_;
  estimate_.height_valid = terrain_initialised_;
  estimate_.vertical_velocity_m_s = velocity_.z();
  estimate_.vertical_velocity_variance = P_(kVz, kVz);
  estimate_.vertical_acceleration_m_s2 = last_acceleration_m_s2_;
  estimate_.cos_tilt = rotation_(2, 2);
  estimate_.altitude_m = position_.z();
  estimate_.altitude_valid = altitude_aided_;
  navigation_.attitude = attitude_;
  navigation_.velocity_m_s = velocity_;
  navigation_.position_m = position_;
  navigation_.angular_velocity_rad_s = last_rate_;
}

}  // namespace ridgeline::gnc
