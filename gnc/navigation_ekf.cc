#include "gnc/navigation_ekf.h"

#include <cmath>
#include <numbers>

namespace ridgeline::gnc {

FieldErrors NavigationEkfConfig::Validate() const {
  FieldErrors errors = core.Validate();
  for (const FieldErrors& section :
       {range.Validate(), barometer.Validate(), gnss.Validate(), magnetometer.Validate()}) {
    errors.insert(errors.end(), section.begin(), section.end());
  }
  RequirePositive("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz, &errors);
  return errors;
}

NavigationEkf::NavigationEkf(const NavigationEkfConfig& config, double gravity_m_s2)
    : acceleration_filter_cutoff_hz_(config.acceleration_filter_cutoff_hz),
      core_(config.core, gravity_m_s2),
      range_(config.range),
      barometer_(config.barometer),
      gnss_(config.gnss),
      magnetometer_(config.magnetometer) {
  Publish();
}

void NavigationEkf::InitialiseNavigation(const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_m_s,
                                         const Eigen::Quaterniond& attitude) {
  core_.InitialiseNavigation(position_m, velocity_m_s, attitude);
  Publish();
}

void NavigationEkf::ResetVertical(double altitude_m, double altitude_std_m, double velocity_m_s,
                                  double velocity_std_m_s) {
  core_.ResetVertical(altitude_m, altitude_std_m, velocity_m_s, velocity_std_m_s);
  Publish();
}

void NavigationEkf::Predict(const vehicle::ImuSample& imu, double dt_s) {
  core_.Predict(imu, dt_s);
  if (dt_s != filter_alpha_dt_s_) {  // the IMU interval is constant: one exp per flight, not per sample
    filter_alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * acceleration_filter_cutoff_hz_ * dt_s);
    filter_alpha_dt_s_ = dt_s;
  }
  last_acceleration_m_s2_ += filter_alpha_ * (core_.acceleration_m_s2().z() - last_acceleration_m_s2_);
  Publish();
}

void NavigationEkf::FuseRange(const vehicle::RangeSample& range, double cos_tilt) {
  range_.Control(range, cos_tilt, &core_, &status_);
  Publish();
}

void NavigationEkf::FuseBarometer(const vehicle::BarometerSample& sample) {
  barometer_.Control(sample, &core_, &status_.barometer);
  Publish();
}

void NavigationEkf::FuseGnss(const vehicle::GnssSample& sample) {
  gnss_.Control(sample, &core_, &status_.gnss);
  Publish();
}

void NavigationEkf::FuseMagnetometer(const vehicle::MagnetometerSample& sample) {
  magnetometer_.Control(sample, &core_, &status_.magnetometer);
  Publish();
}

void NavigationEkf::Publish() {
  estimate_.height_above_ground_m = core_.position_m().z() - core_.terrain_m();
  estimate_.height_valid = core_.terrain_initialised();
  estimate_.vertical_velocity_m_s = core_.velocity_m_s().z();
  estimate_.vertical_velocity_variance = core_.covariance()(NavigationFilterCore::kVz, NavigationFilterCore::kVz);
  estimate_.vertical_acceleration_m_s2 = last_acceleration_m_s2_;
  estimate_.cos_tilt = core_.rotation()(2, 2);
  estimate_.altitude_m = core_.position_m().z();
  estimate_.altitude_valid = core_.altitude_aided();
  navigation_.attitude = core_.attitude();
  navigation_.velocity_m_s = core_.velocity_m_s();
  navigation_.position_m = core_.position_m();
  navigation_.angular_velocity_rad_s = core_.angular_velocity_rad_s();
}

}  // namespace ridgeline::gnc
