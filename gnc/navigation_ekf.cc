#include "gnc/navigation_ekf.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ridgeline::gnc {

FieldErrors NavigationEkfConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("accel_noise_m_s2_sqrt_hz", accel_noise_m_s2_sqrt_hz, &errors);
  RequireNonNegative("accel_bias_noise_m_s3_sqrt_hz", accel_bias_noise_m_s3_sqrt_hz, &errors);
  RequirePositive("initial_bias_std_m_s2", initial_bias_std_m_s2, &errors);
  RequirePositive("initial_altitude_std_m", initial_altitude_std_m, &errors);
  RequirePositive("initial_velocity_std_m_s", initial_velocity_std_m_s, &errors);
  RequirePositive("terrain_noise_m_sqrt_s", terrain_noise_m_sqrt_s, &errors);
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
  RequirePositive("barometer_noise_std_m", barometer_noise_std_m, &errors);
  RequirePositive("barometer_gate_sigma", barometer_gate_sigma, &errors);
  RequirePositive("gnss_gate_sigma", gnss_gate_sigma, &errors);
  RequirePositive("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz, &errors);
  return errors;
}

NavigationEkf::NavigationEkf(const NavigationEkfConfig& config, double gravity_m_s2)
    : config_(config),
      gravity_m_s2_(gravity_m_s2),
      min_cos_tilt_(std::cos(config.max_tilt_deg * std::numbers::pi / 180.0)) {
  P_(kAltitude, kAltitude) = config.initial_altitude_std_m * config.initial_altitude_std_m;
  P_(kVelocity, kVelocity) = config.initial_velocity_std_m_s * config.initial_velocity_std_m_s;
  P_(kBias, kBias) = config.initial_bias_std_m_s2 * config.initial_bias_std_m_s2;
  P_(kTerrain, kTerrain) = P_(kAltitude, kAltitude);
  Publish();
}

void NavigationEkf::ResetVertical(double altitude_m, double altitude_std_m, double velocity_m_s,
                                  double velocity_std_m_s) {
  x_[kAltitude] = altitude_m;
  x_[kVelocity] = velocity_m_s;
  P_.row(kAltitude).setZero();
  P_.col(kAltitude).setZero();
  P_.row(kVelocity).setZero();
  P_.col(kVelocity).setZero();
  P_(kAltitude, kAltitude) = altitude_std_m * altitude_std_m;
  P_(kVelocity, kVelocity) = velocity_std_m_s * velocity_std_m_s;
  altitude_aided_ = true;
  Publish();
}

void NavigationEkf::Predict(const vehicle::ImuSample& imu, const Eigen::Matrix3d& body_to_world, double dt_s) {
  const double a = body_to_world.row(2).dot(imu.specific_force_m_s2) - gravity_m_s2_ - x_[kBias];
  x_[kAltitude] += x_[kVelocity] * dt_s + 0.5 * a * dt_s * dt_s;
  x_[kVelocity] += a * dt_s;
  Matrix f = Matrix::Identity();
  f(kAltitude, kVelocity) = dt_s;
  f(kAltitude, kBias) = -0.5 * dt_s * dt_s;
  f(kVelocity, kBias) = -dt_s;
  P_ = f * P_ * f.transpose();
  // Accelerometer white noise enters as a velocity random walk (with its
  // exact z and z-w terms), bias and terrain as random walks.
  const double qa = config_.accel_noise_m_s2_sqrt_hz * config_.accel_noise_m_s2_sqrt_hz;
  P_(kAltitude, kAltitude) += qa * dt_s * dt_s * dt_s / 3.0;
  P_(kAltitude, kVelocity) += qa * dt_s * dt_s / 2.0;
  P_(kVelocity, kAltitude) += qa * dt_s * dt_s / 2.0;
  P_(kVelocity, kVelocity) += qa * dt_s;
  P_(kBias, kBias) += config_.accel_bias_noise_m_s3_sqrt_hz * config_.accel_bias_noise_m_s3_sqrt_hz * dt_s;
  P_(kTerrain, kTerrain) += config_.terrain_noise_m_sqrt_s * config_.terrain_noise_m_sqrt_s * dt_s;
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.acceleration_filter_cutoff_hz * dt_s);
  last_acceleration_m_s2_ += alpha * (a - last_acceleration_m_s2_);
  Publish();
}

bool NavigationEkf::FuseScalar(const Vector& h, double innovation, double r, double gate_sigma,
                               AidSourceStatus* status) {
  const Vector ph = P_ * h;
  const double s = h.dot(ph) + r;
  status->innovation = innovation;
  status->innovation_variance = s;
  status->test_ratio = innovation * innovation / (gate_sigma * gate_sigma * s);
  status->rejected = status->test_ratio > 1.0;
  if (status->rejected) {
    ++status->rejected_count;
    return false;
  }
  const Vector k = ph / s;
  x_ += k * innovation;
  // Joseph form keeps P symmetric and positive.
  const Matrix i_kh = Matrix::Identity() - k * h.transpose();
  P_ = i_kh * P_ * i_kh.transpose() + k * r * k.transpose();
  ++status->fused_count;
  return true;
}

void NavigationEkf::ResetTerrain(double height_m, double range_variance) {
  // t = z - h: Var(t) = P_zz + R, Cov(t, x_i) = Cov(z, x_i).
  x_[kTerrain] = x_[kAltitude] - height_m;
  P_.row(kTerrain) = P_.row(kAltitude);
  P_.col(kTerrain) = P_.col(kAltitude);
  P_(kTerrain, kTerrain) = P_(kAltitude, kAltitude) + range_variance;
  terrain_initialised_ = true;
}

void NavigationEkf::FuseRange(const vehicle::RangeSample& range, double cos_tilt) {
  // Control: usable sample?
  if (!range.valid || range.range_m < config_.min_range_m || range.range_m > config_.max_range_m ||
      cos_tilt < min_cos_tilt_) {
    status_.range.rejected = true;
    ++status_.range.rejected_count;
    has_previous_range_ = false;
    return;
  }
  const double height = range.range_m * cos_tilt;
  const double r = config_.range_noise_std_m * config_.range_noise_std_m +
                   config_.range_resolution_m * config_.range_resolution_m / 12.0 +
                   std::pow(config_.range_scale_error * range.range_m, 2);
  // Kinematic consistency: range rate against the vertical velocity.
  if (has_previous_range_ && range.time_s > previous_range_time_s_) {
    const double dt = range.time_s - previous_range_time_s_;
    const double rate_innovation = (height - previous_height_m_) / dt - x_[kVelocity];
    const double variance = 2.0 * r / (dt * dt) + P_(kVelocity, kVelocity);
    const double ratio = std::min(10.0, rate_innovation * rate_innovation /
                                            (config_.kinematic_gate_sigma * config_.kinematic_gate_sigma * variance));
    status_.range_kinematic_test_ratio += (1.0 - std::exp(-dt / 1.0)) * (ratio - status_.range_kinematic_test_ratio);
  }
  has_previous_range_ = true;
  previous_height_m_ = height;
  previous_range_time_s_ = range.time_s;

  if (!terrain_initialised_) {
    ResetTerrain(height, r);
    ++status_.range.fused_count;
    Publish();
    return;
  }
  // Update and fuse.
  Vector h = Vector::Zero();
  h[kAltitude] = 1.0;
  h[kTerrain] = -1.0;
  const double innovation = height - (x_[kAltitude] - x_[kTerrain]);
  if (FuseScalar(h, innovation, r, config_.range_gate_sigma, &status_.range)) {
    pending_rejections_ = 0;
  } else {
    // Reset: consecutive agreeing rejections are a terrain step.
    if (pending_rejections_ == 0 || std::max(pending_max_m_, height) - std::min(pending_min_m_, height) >
                                        config_.terrain_reset_spread_m) {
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
  Vector h = Vector::Zero();
  h[kAltitude] = 1.0;
  const double r = config_.barometer_noise_std_m * config_.barometer_noise_std_m;
  if (!altitude_aided_) {
    // First altitude aid: take it as the reference (terrain moves with z).
    const double shift = sample.altitude_m - x_[kAltitude];
    x_[kAltitude] += shift;
    x_[kTerrain] += shift;
    altitude_aided_ = true;
  }
  FuseScalar(h, sample.altitude_m - x_[kAltitude], r, config_.barometer_gate_sigma, &status_.barometer);
  Publish();
}

void NavigationEkf::FuseGnss(const vehicle::GnssSample& sample) {
  if (!sample.valid) return;
  Vector h = Vector::Zero();
  h[kAltitude] = 1.0;
  FuseScalar(h, sample.position_m.z() - x_[kAltitude], sample.vertical_accuracy_m * sample.vertical_accuracy_m,
             config_.gnss_gate_sigma, &status_.gnss);
  h.setZero();
  h[kVelocity] = 1.0;
  FuseScalar(h, sample.velocity_m_s.z() - x_[kVelocity], sample.speed_accuracy_m_s * sample.speed_accuracy_m_s,
             config_.gnss_gate_sigma, &status_.gnss);
  altitude_aided_ = true;
  Publish();
}

void NavigationEkf::FuseMagnetometer(const vehicle::MagnetometerSample& /*sample*/) {
  // No heading state in the vertical channel: nothing to correct.
}

void NavigationEkf::Publish() {
  estimate_.height_above_ground_m = x_[kAltitude] - x_[kTerrain];
  estimate_.height_valid = terrain_initialised_;
  estimate_.vertical_velocity_m_s = x_[kVelocity];
  estimate_.vertical_velocity_variance = P_(kVelocity, kVelocity);
  estimate_.vertical_acceleration_m_s2 = last_acceleration_m_s2_;
  estimate_.altitude_m = x_[kAltitude];
  estimate_.altitude_valid = altitude_aided_;
}

}  // namespace ridgeline::gnc
