#include "gnc/paper_vertical_velocity_ekf.h"

#include <cmath>
#include <numbers>

namespace ridgeline::gnc {

FieldErrors PaperEkfConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("velocity_process_noise_m_s2_sqrt_hz", velocity_process_noise_m_s2_sqrt_hz, &errors);
  RequirePositive("range_noise_std_m", range_noise_std_m, &errors);
  RequirePositive("barometer_noise_std_m", barometer_noise_std_m, &errors);
  RequireNonNegative("range_resolution_m", range_resolution_m, &errors);
  RequireInRange("innovation_gate_sigma", innovation_gate_sigma, 1.0, 100.0, &errors);
  RequirePositive("initial_velocity_std_m_s", initial_velocity_std_m_s, &errors);
  RequirePositive("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz, &errors);
  return errors;
}

PaperVerticalVelocityEkf::PaperVerticalVelocityEkf(const PaperEkfConfig& config, double gravity_m_s2)
    : config_(config), gravity_m_s2_(gravity_m_s2) {
  Reset(0.0);
}

void PaperVerticalVelocityEkf::Reset(double vertical_velocity_m_s) {
  estimate_.vertical_velocity_m_s = vertical_velocity_m_s;
  variance_ = config_.initial_velocity_std_m_s * config_.initial_velocity_std_m_s;
  estimate_.vertical_velocity_variance = variance_;
}

void PaperVerticalVelocityEkf::Predict(const vehicle::ImuSample& imu, double dt_s) {
  const double acceleration_up = body_to_world_.row(2).dot(imu.specific_force_m_s2) - gravity_m_s2_;
  estimate_.vertical_velocity_m_s += acceleration_up * dt_s;
  const double q = config_.velocity_process_noise_m_s2_sqrt_hz;
  variance_ += q * q * dt_s;
  estimate_.vertical_velocity_variance = variance_;
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.acceleration_filter_cutoff_hz * dt_s);
  estimate_.vertical_acceleration_m_s2 += alpha * (acceleration_up - estimate_.vertical_acceleration_m_s2);
}

void PaperVerticalVelocityEkf::FuseRange(const vehicle::RangeSample& range, double cos_tilt) {
  if (!range.valid || cos_tilt <= 0.0) {
    has_previous_range_ = false;
    return;
  }
  const double height = range.range_m * cos_tilt;
  estimate_.height_above_ground_m = height;
  estimate_.height_valid = true;
  if (has_previous_range_ && range.time_s > previous_time_s_) {
    const double interval = range.time_s - previous_time_s_;
    const double differential = (height - previous_height_m_) / interval;
    const double sigma2 = config_.range_noise_std_m * config_.range_noise_std_m +
                          config_.range_resolution_m * config_.range_resolution_m / 12.0;
    const double measurement_variance = 2.0 * sigma2 / (interval * interval);
    FuseVelocity(differential, measurement_variance, &status_.range);
  }
  has_previous_range_ = true;
  previous_height_m_ = height;
  previous_time_s_ = range.time_s;
}

void PaperVerticalVelocityEkf::FuseVelocity(double z, double r, AidSourceStatus* status) {
  const double innovation = z - estimate_.vertical_velocity_m_s;
  const double innovation_variance = variance_ + r;
  const double gate = config_.innovation_gate_sigma;
  status->innovation = innovation;
  status->innovation_variance = innovation_variance;
  status->test_ratio = innovation * innovation / (gate * gate * innovation_variance);
  status->rejected = status->test_ratio > 1.0;
  if (status->rejected) {
    ++status->rejected_count;
    return;
  }
  const double gain = variance_ / innovation_variance;
  estimate_.vertical_velocity_m_s += gain * innovation;
  variance_ *= (1.0 - gain);
  estimate_.vertical_velocity_variance = variance_;
  ++status->fused_count;
}

void PaperVerticalVelocityEkf::FuseBarometer(const vehicle::BarometerSample& sample) {
  if (!config_.use_barometer) return;
  if (has_previous_baro_ && sample.time_s > previous_baro_time_s_) {
    const double interval = sample.time_s - previous_baro_time_s_;
    const double sigma = config_.barometer_noise_std_m;
    FuseVelocity((sample.altitude_m - previous_baro_altitude_m_) / interval,
                 2.0 * sigma * sigma / (interval * interval), &status_.barometer);
  }
  has_previous_baro_ = true;
  previous_baro_altitude_m_ = sample.altitude_m;
  previous_baro_time_s_ = sample.time_s;
}

void PaperVerticalVelocityEkf::FuseGnss(const vehicle::GnssSample& sample) {
  if (!config_.use_gnss || !sample.valid) return;
  FuseVelocity(sample.velocity_m_s.z(), sample.speed_accuracy_m_s * sample.speed_accuracy_m_s, &status_.gnss);
}

}  // namespace ridgeline::gnc
