#pragma once
/// @file
/// Navigation EKF `nav_ekf`, vertical channel with terrain as a state (PX4
/// EKF2 style, field-notes.md).
///
/// State x = [z, w, b, t]: altitude z (world up) [m], vertical velocity w
/// [m/s], accelerometer vertical bias b [m/s^2], terrain height t under the
/// vehicle [m]; clearance h = z - t.
/// Prediction (IMU): a = (R f_b)_z - g - b; z += w dt + a dt^2 / 2; w += a dt;
///   b, t random walks; Q from the accelerometer noise density q_a, the bias
///   walk q_b and the terrain walk q_t.
/// Aid sources (each: control -> update -> fuse -> reset, see height_estimator.h):
///   - range: h = range cos(tilt), H = [1 0 0 -1],
///     R = sigma_r^2 + res^2/12 + (scale_error range)^2; control rejects
///     invalid samples, ranges outside [min, max] and tilt beyond max_tilt;
///     innovation gate; reset: `terrain_reset_samples` consecutive gated-out
///     samples that agree within `terrain_reset_spread_m` are a terrain step
///     (a box edge): t is reset to z - h (with P re-derived), z, w, b untouched;
///     kinematic consistency: range rate vs w, test ratio low-passed (1 s);
///   - barometer: z, R = sigma_b^2, gate;
///   - GNSS: z (R = vertical accuracy^2) and w (R = speed accuracy^2), gate;
///   - magnetometer: no vertical-channel state to correct (accepted, unused).
/// Not estimated here (yet): attitude and horizontal position/velocity; the
/// flight loop supplies the attitude used for the rotation and tilt.
/// Per step cost: fixed-size 4x4 Eigen matrices, no allocation.

#include <Eigen/Core>

#include "gnc/height_estimator.h"
#include "world/field_error.h"

namespace ridgeline::gnc {

struct NavigationEkfConfig {
  double accel_noise_m_s2_sqrt_hz = 0.01;        ///< q_a (paper_ekf's margin over 2.9e-3) [m/s^2/sqrt(Hz)].
  double accel_bias_noise_m_s3_sqrt_hz = 1e-3;   ///< q_b [m/s^3/sqrt(Hz)].
  double initial_bias_std_m_s2 = 0.05;           ///< sqrt(P_bb) at start [m/s^2].
  double initial_altitude_std_m = 10.0;          ///< sqrt(P_zz) before any altitude aid [m].
  double initial_velocity_std_m_s = 0.1;         ///< sqrt(P_ww) at start [m/s].
  double terrain_noise_m_sqrt_s = 0.1;           ///< q_t, terrain random walk [m/sqrt(s)].
  double range_noise_std_m = 0.025;              ///< sigma_r (Lidar-Lite accuracy) [m].
  double range_resolution_m = 0.01;              ///< Quantisation [m].
  double range_scale_error = 0.01;               ///< Scale error (PX4 EKF2_RNG_SFE 0.01) [m/m].
  double range_gate_sigma = 5.0;                 ///< Innovation gate (PX4 EKF2_RNG_GATE 5) [sigma].
  double min_range_m = 0.05;                     ///< Shorter ranges rejected [m].
  double max_range_m = 40.0;                     ///< Longer ranges rejected [m].
  double max_tilt_deg = 45.0;                    ///< Samples beyond this tilt rejected (PX4: cos 0.7071) [deg].
  int terrain_reset_samples = 8;                 ///< Consecutive agreeing rejections that reset t [-].
  double terrain_reset_spread_m = 0.15;          ///< Their max - min must stay within this [m].
  double kinematic_gate_sigma = 5.0;             ///< Gate of the range-rate consistency test [sigma].
  double barometer_noise_std_m = 0.08;           ///< sigma_b (field notes, 1 Pa) [m].
  double barometer_gate_sigma = 5.0;             ///< [sigma].
  double gnss_gate_sigma = 5.0;                  ///< [sigma].
  double acceleration_filter_cutoff_hz = 20.0;   ///< Low-pass of the published acceleration [Hz].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("accel_noise_m_s2_sqrt_hz", accel_noise_m_s2_sqrt_hz);
    visitor.Optional("accel_bias_noise_m_s3_sqrt_hz", accel_bias_noise_m_s3_sqrt_hz);
    visitor.Optional("initial_bias_std_m_s2", initial_bias_std_m_s2);
    visitor.Optional("initial_altitude_std_m", initial_altitude_std_m);
    visitor.Optional("initial_velocity_std_m_s", initial_velocity_std_m_s);
    visitor.Optional("terrain_noise_m_sqrt_s", terrain_noise_m_sqrt_s);
    visitor.Optional("range_noise_std_m", range_noise_std_m);
    visitor.Optional("range_resolution_m", range_resolution_m);
    visitor.Optional("range_scale_error", range_scale_error);
    visitor.Optional("range_gate_sigma", range_gate_sigma);
    visitor.Optional("min_range_m", min_range_m);
    visitor.Optional("max_range_m", max_range_m);
    visitor.Optional("max_tilt_deg", max_tilt_deg);
    visitor.Optional("terrain_reset_samples", terrain_reset_samples);
    visitor.Optional("terrain_reset_spread_m", terrain_reset_spread_m);
    visitor.Optional("kinematic_gate_sigma", kinematic_gate_sigma);
    visitor.Optional("barometer_noise_std_m", barometer_noise_std_m);
    visitor.Optional("barometer_gate_sigma", barometer_gate_sigma);
    visitor.Optional("gnss_gate_sigma", gnss_gate_sigma);
    visitor.Optional("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz);
  }
  FieldErrors Validate() const;
};

class NavigationEkf final : public HeightEstimator {
 public:
  using Vector = Eigen::Matrix<double, 4, 1>;
  using Matrix = Eigen::Matrix<double, 4, 4>;
  enum Index { kAltitude = 0, kVelocity = 1, kBias = 2, kTerrain = 3 };

  NavigationEkf(const NavigationEkfConfig& config, double gravity_m_s2);

  /// Sets the altitude and vertical velocity with standard deviations (e.g.
  /// a known start); the terrain is set from the next valid range.
  void ResetVertical(double altitude_m, double altitude_std_m, double velocity_m_s, double velocity_std_m_s);

  void Predict(const vehicle::ImuSample& imu, const Eigen::Matrix3d& body_to_world, double dt_s) override;
  void FuseRange(const vehicle::RangeSample& range, double cos_tilt) override;
  void FuseBarometer(const vehicle::BarometerSample& sample) override;
  void FuseGnss(const vehicle::GnssSample& sample) override;
  void FuseMagnetometer(const vehicle::MagnetometerSample& sample) override;

  const HeightEstimate& estimate() const override { return estimate_; }
  const EstimatorStatus& status() const override { return status_; }
  std::string name() const override { return "nav_ekf"; }
  const Vector& state() const { return x_; }
  const Matrix& covariance() const { return P_; }
  bool terrain_initialised() const { return terrain_initialised_; }

 private:
  /// Scalar update with row `h`, innovation `innovation`, variance `r`;
  /// publishes into `status`; returns true when fused.
  bool FuseScalar(const Vector& h, double innovation, double r, double gate_sigma, AidSourceStatus* status);
  /// Sets t = z - height with the covariance of that relation.
  void ResetTerrain(double height_m, double range_variance);
  void Publish();

  NavigationEkfConfig config_;
  double gravity_m_s2_;
  double min_cos_tilt_;
  Vector x_ = Vector::Zero();
  Matrix P_ = Matrix::Zero();
  HeightEstimate estimate_;
  EstimatorStatus status_;
  bool terrain_initialised_ = false;
  bool altitude_aided_ = false;       ///< An altitude aid (baro, GNSS, reset) has been fused.
  int pending_rejections_ = 0;        ///< Consecutive gated-out range samples.
  double pending_min_m_ = 0.0;        ///< Their smallest height [m].
  double pending_max_m_ = 0.0;        ///< Their largest height [m].
  bool has_previous_range_ = false;
  double previous_height_m_ = 0.0;
  double previous_range_time_s_ = 0.0;
  double last_acceleration_m_s2_ = 0.0;
};

}  // namespace ridgeline::gnc
