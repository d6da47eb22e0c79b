#pragma once
/// @file
/// The paper's vertical-velocity filter (`paper_ekf`, paper section 3.1, eq. 30).
///
/// State X = vertical velocity w (world up) [m/s]. Prediction from the
/// accelerometer's velocity increment a_k = (R f_b - g e_z)_z dt:
///   X_k^- = X_{k-1} + a_k,  P_k^- = P_{k-1} + q^2 dt
/// Update from the rangefinder differential over one sample interval:
///   Z_k = (h_k - h_{k-1}) / (t_k - t_{k-1}),  h = range cos(tilt), H = 1,
///   R_k = 2 (sigma_r^2 + res^2 / 12) / (t_k - t_{k-1})^2.
/// Choices the paper leaves open (documented in docs/gnc.md): the values of
/// q and R above, and a 5-sigma innovation gate. A terrain step (a box edge)
/// is a step in h, so its differential is an outlier of ~h_step/dt; the gate
/// rejects it, and the next differential is taken from the new surface, so
/// the velocity estimate is not kicked by the edge.
///
/// The height estimate passed to the controllers is the latest tilt-corrected
/// range, as in the paper's flight code; the filter never differentiates raw
/// range noise into the controllers' derivative terms.

#include <Eigen/Core>

#include "core/field_error.h"
#include "gnc/height_estimate.h"
#include "gnc/state_estimator.h"
#include "vehicle/imu.h"
#include "vehicle/rangefinder.h"

namespace ridgeline::gnc {

struct PaperEkfConfig {
  /// Process noise density of the velocity random walk q [m/s^2/sqrt(Hz)].
  double velocity_process_noise_m_s2_sqrt_hz = 0.01;
  double range_noise_std_m = 0.025;     ///< Assumed range noise sigma_r [m].
  double range_resolution_m = 0.01;     ///< Assumed range quantisation [m].
  double innovation_gate_sigma = 5.0;   ///< Gate on |innovation| / sqrt(S).
  double barometer_noise_std_m = 0.08;  ///< Assumed baro altitude noise sigma_b [m] (MS5611 class, 1 Pa).
  /// Fuse barometer differentials (off by default: the paper's flight code
  /// used range and accelerometer only).
  bool use_barometer = false;
  /// Fuse GNSS vertical velocity (off by default: the paper's flight fused
  /// range and accelerometer, and the fix arrives 120 ms late while this
  /// filter has no delay compensation, so during a climb it pulls the
  /// velocity toward a stale value).
  bool use_gnss = false;
  double initial_velocity_std_m_s = 0.1;  ///< Initial sqrt(P) [m/s].
  /// Cut-off of the first-order low-pass on the vertical acceleration used by
  /// the cascade's inner derivative term [Hz].
  double acceleration_filter_cutoff_hz = 20.0;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("velocity_process_noise_m_s2_sqrt_hz", velocity_process_noise_m_s2_sqrt_hz);
    visitor.Optional("range_noise_std_m", range_noise_std_m);
    visitor.Optional("range_resolution_m", range_resolution_m);
    visitor.Optional("innovation_gate_sigma", innovation_gate_sigma);
    visitor.Optional("barometer_noise_std_m", barometer_noise_std_m);
    visitor.Optional("use_barometer", use_barometer);
    visitor.Optional("use_gnss", use_gnss);
    visitor.Optional("initial_velocity_std_m_s", initial_velocity_std_m_s);
    visitor.Optional("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz);
  }
  FieldErrors Validate() const;
};

class PaperVerticalVelocityEkf final : public StateEstimator {
 public:
  PaperVerticalVelocityEkf(const PaperEkfConfig& config, double gravity_m_s2);

  /// Starts from a known vertical velocity [m/s].
  void Reset(double vertical_velocity_m_s);

  /// The attitude (body -> world) the next Predict rotates the specific force by.
  void SetExternalAttitude(const Eigen::Matrix3d& body_to_world) override { body_to_world_ = body_to_world; }
  /// Prediction step with one IMU sample; `dt_s` the time since the last one.
  void Predict(const vehicle::ImuSample& imu, double dt_s) override;

  /// Range aid: height reference and differential-velocity update.
  /// `cos_tilt` = body z . world z at the sample.
  void FuseRange(const vehicle::RangeSample& range, double cos_tilt) override;

  /// Barometer aid: the altitude differential over one sample,
  /// Z = (z_k - z_{k-1}) / dt, R = 2 sigma_b^2 / dt^2, same gate.
  void FuseBarometer(const vehicle::BarometerSample& sample) override;
  /// GNSS aid: the vertical velocity, R = speed accuracy^2, same gate.
  void FuseGnss(const vehicle::GnssSample& sample) override;

  const HeightEstimate& estimate() const override { return estimate_; }
  const EstimatorStatus& status() const override { return status_; }
  const AidSourceStatus& range_status() const { return status_.range; }
  std::string name() const override { return "paper_ekf"; }

 private:
  PaperEkfConfig config_;
  double gravity_m_s2_;
  Eigen::Matrix3d body_to_world_ = Eigen::Matrix3d::Identity();
  HeightEstimate estimate_;
  EstimatorStatus status_;
  /// Scalar update of the velocity with measurement `z`, variance `r`.
  void FuseVelocity(double z, double r, AidSourceStatus* status);
  bool has_previous_baro_ = false;
  double previous_baro_altitude_m_ = 0.0;
  double previous_baro_time_s_ = 0.0;
  double variance_ = 0.0;
  bool has_previous_range_ = false;
  double previous_height_m_ = 0.0;
  double previous_time_s_ = 0.0;
};

}  // namespace ridgeline::gnc
