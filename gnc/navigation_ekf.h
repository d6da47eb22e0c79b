#pragma once
/// @file
/// Navigation EKF `nav_ekf`: an error-state EKF in the PX4 EKF2 style
/// with terrain height as a state.
///
/// Nominal state: attitude q (body FLU -> world ENU), velocity v and
/// position p (world ENU), gyro bias b_g and accelerometer bias b_a (body),
/// terrain height t under the vehicle; clearance h = p_z - t.
/// Error state (16): dx = [dtheta, dv, dp, db_g, db_a, dt] with the attitude
/// error in the world frame, q_true = Exp(dtheta) q.
///
/// Strapdown (every IMU sample, dt): w = w_m - b_g, f = f_m - b_a,
///   q <- q Exp(w dt), a = R_mid f - g e_z, p <- p + v dt + a dt^2/2, v <- v + a dt.
/// Covariance prediction (at `covariance_rate_hz` over the accumulated
/// interval T and world specific-force increment dV): F = I + G with
///   G_theta,bg = -R T, G_v,theta = -[dV]x, G_v,ba = -R T, G_p,v = I T,
///   P <- F P F^T + Q, Q = diag(q_g^2 T, q_a^2 T (p-v terms exact),
///   q_bg^2 T, q_ba^2 T, q_t^2 T + (T grad |v_xy|)^2)   (PX4 terrain noise).
/// Aid sources (each: control -> update -> fuse -> reset, height_estimator.h),
/// scalar sequential fusion, K = P H^T / S, P <- P - K S K^T, error injected
/// into the nominal state:
///   - range: h = range cos(tilt), H = dp_z - dt - (h / cos(tilt)) (b x e_z) . dtheta
///     (b = body z in the world: a tilt error changes cos(tilt)),
///     R = sigma_r^2 + res^2/12 + (scale_error range)^2; control rejects
///     invalid samples, ranges outside [min, max), tilt beyond max_tilt and
///     stuck readings (unchanged within the resolution for `stuck_samples`
///     samples while the altitude estimate moved by `stuck_motion_m`);
///     innovation gate; reset: `terrain_reset_samples` consecutive gated-out
///     samples that agree within `terrain_reset_spread_m` are a terrain step
///     (a box edge): t <- p_z - h, P re-derived, the vehicle states untouched;
///     kinematic consistency: range rate vs v_z, test ratio low-passed (1 s);
///   - barometer: p_z (height reference), R = sigma_b^2, gate; the first
///     sample sets the altitude when nothing else has;
///   - GNSS: p_x, p_y, v_x, v_y, v_z; latency compensated with a state
///     history (see FuseGnss); reset to the fix when no position is known;
///   - magnetometer: heading of the field rotated to the world by the
///     estimate against the declination, H = [-u_z u_x / u_h^2,
///     -u_z u_y / u_h^2, 1] on dtheta (u = R m_b, its horizontal part taken
///     along the expected direction); reset (yaw alignment)
///     on the first sample when the attitude came from the accelerometer.
/// Fixed-size Eigen throughout, no allocation per step.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>

#include "core/field_error.h"
#include "gnc/state_estimator.h"

namespace ridgeline::gnc {

struct NavigationEkfConfig {
  double accel_noise_m_s2_sqrt_hz = 0.01;        ///< q_a (paper_ekf's margin over 2.9e-3) [m/s^2/sqrt(Hz)].
  double accel_bias_noise_m_s3_sqrt_hz = 1e-3;   ///< q_ba [m/s^3/sqrt(Hz)].
  double gyro_noise_rad_s_sqrt_hz = 1e-3;        ///< q_g (margin over the MPU9250's 1.75e-4) [rad/s/sqrt(Hz)].
  double gyro_bias_noise_rad_s2_sqrt_hz = 1e-4;  ///< q_bg (PX4 SITL walk 3.9e-5 with margin) [rad/s^2/sqrt(Hz)].
  double initial_bias_std_m_s2 = 0.05;           ///< sqrt(P_ba) per axis at start [m/s^2].
  double initial_gyro_bias_std_rad_s = 0.01;     ///< sqrt(P_bg) per axis at start (PX4 turn-on 0.0087) [rad/s].
  double initial_altitude_std_m = 10.0;          ///< sqrt(P_zz) before any altitude aid [m].
  double initial_velocity_std_m_s = 0.1;         ///< sqrt(P_vv) per axis at start [m/s].
  double initial_position_std_m = 0.5;           ///< Horizontal sqrt(P_pp) of a handed-over launch state [m].
  double initial_tilt_std_rad = 0.05;            ///< Roll/pitch sqrt(P) at start [rad].
  double initial_heading_std_rad = 0.1;          ///< Yaw sqrt(P) of a handed-over launch state [rad].
  double covariance_rate_hz = 100.0;             ///< Covariance prediction rate (EKF2: 100 Hz) [Hz].
  double terrain_noise_m_sqrt_s = 0.1;           ///< q_t, terrain random walk [m/sqrt(s)].
  double terrain_gradient = 0.5;                 ///< Terrain noise per horizontal metre (PX4 EKF2_TERR_GRAD) [m/m].
  double range_noise_std_m = 0.025;              ///< sigma_r (Lidar-Lite accuracy) [m].
  double range_resolution_m = 0.01;              ///< Quantisation [m].
  double range_scale_error = 0.01;               ///< Scale error (PX4 EKF2_RNG_SFE 0.01) [m/m].
  double range_gate_sigma = 5.0;                 ///< Innovation gate (PX4 EKF2_RNG_GATE 5) [sigma].
  double min_range_m = 0.05;                     ///< Shorter ranges rejected [m].
  double max_range_m = 40.0;                     ///< Ranges at or beyond this rejected (a unit's "max" report) [m].
  double max_tilt_deg = 45.0;                    ///< Samples beyond this tilt rejected (PX4: cos 0.7071) [deg].
  int terrain_reset_samples = 8;                 ///< Consecutive agreeing rejections that reset t [-].
  double terrain_reset_spread_m = 0.15;          ///< Their max - min must stay within this [m].
  double kinematic_gate_sigma = 5.0;             ///< Gate of the range-rate consistency test [sigma].
  int stuck_samples = 20;                        ///< Unchanged readings before a stuck check (drivers: 20) [-].
  double stuck_motion_m = 0.05;                  ///< Altitude change over them that makes them stuck [m].
  double barometer_noise_std_m = 0.08;           ///< sigma_b (MS5611 class, 1 Pa) [m].
  double barometer_gate_sigma = 5.0;             ///< (PX4 EKF2_BARO_GATE 5) [sigma].
  double gnss_gate_sigma = 5.0;                  ///< Position and velocity gates (EKF2_GPS_P/V_GATE 5) [sigma].
  bool gnss_latency_compensation = true;         ///< Innovation against the state at the fix's time of validity.
  double heading_noise_rad = 0.05;               ///< Magnetometer heading noise, 1 sigma (chosen) [rad].
  double heading_gate_sigma = 5.0;               ///< [sigma].
  double magnetic_declination_deg = 0.0;         ///< Field direction east of north (default field: 0) [deg].
  double acceleration_filter_cutoff_hz = 20.0;   ///< Low-pass of the published acceleration [Hz].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("accel_noise_m_s2_sqrt_hz", accel_noise_m_s2_sqrt_hz);
    visitor.Optional("accel_bias_noise_m_s3_sqrt_hz", accel_bias_noise_m_s3_sqrt_hz);
    visitor.Optional("gyro_noise_rad_s_sqrt_hz", gyro_noise_rad_s_sqrt_hz);
    visitor.Optional("gyro_bias_noise_rad_s2_sqrt_hz", gyro_bias_noise_rad_s2_sqrt_hz);
    visitor.Optional("initial_bias_std_m_s2", initial_bias_std_m_s2);
    visitor.Optional("initial_gyro_bias_std_rad_s", initial_gyro_bias_std_rad_s);
    visitor.Optional("initial_altitude_std_m", initial_altitude_std_m);
    visitor.Optional("initial_velocity_std_m_s", initial_velocity_std_m_s);
    visitor.Optional("initial_position_std_m", initial_position_std_m);
    visitor.Optional("initial_tilt_std_rad", initial_tilt_std_rad);
    visitor.Optional("initial_heading_std_rad", initial_heading_std_rad);
    visitor.Optional("covariance_rate_hz", covariance_rate_hz);
    visitor.Optional("terrain_noise_m_sqrt_s", terrain_noise_m_sqrt_s);
    visitor.Optional("terrain_gradient", terrain_gradient);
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
    visitor.Optional("stuck_samples", stuck_samples);
    visitor.Optional("stuck_motion_m", stuck_motion_m);
    visitor.Optional("barometer_noise_std_m", barometer_noise_std_m);
    visitor.Optional("barometer_gate_sigma", barometer_gate_sigma);
    visitor.Optional("gnss_gate_sigma", gnss_gate_sigma);
    visitor.Optional("gnss_latency_compensation", gnss_latency_compensation);
    visitor.Optional("heading_noise_rad", heading_noise_rad);
    visitor.Optional("heading_gate_sigma", heading_gate_sigma);
    visitor.Optional("magnetic_declination_deg", magnetic_declination_deg);
    visitor.Optional("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz);
  }
  FieldErrors Validate() const;
};

class NavigationEkf final : public StateEstimator {
 public:
  static constexpr int kStates = 16;
  using Vector = Eigen::Matrix<double, kStates, 1>;
  using Matrix = Eigen::Matrix<double, kStates, kStates>;
  /// First index of each error-state block.
  enum Index { kAttitude = 0, kVelocity = 3, kPosition = 6, kGyroBias = 9, kAccelBias = 12, kTerrain = 15 };
  /// IMU samples kept for the GNSS latency (0.512 s at 1 kHz).
  static constexpr int kHistorySamples = 512;

  NavigationEkf(const NavigationEkfConfig& config, double gravity_m_s2);

  /// Sets the altitude and vertical velocity with standard deviations (e.g.
  /// a known start); the terrain is set from the next valid range.
  void ResetVertical(double altitude_m, double altitude_std_m, double velocity_m_s, double velocity_std_m_s);

  void InitialiseNavigation(const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_m_s,
                            const Eigen::Quaterniond& attitude) override;
  /// Strapdown of the nominal state; `body_to_world` is not used (the
  /// filter's own attitude rotates the specific force). Without a launch
  /// state, the first sample levels the attitude from the accelerometer.
  void Predict(const vehicle::ImuSample& imu, double dt_s) override;
  void FuseRange(const vehicle::RangeSample& range, double cos_tilt) override;
  void FuseBarometer(const vehicle::BarometerSample& sample) override;
  /// Latency: the innovation is formed against the state at the fix's time
  /// of validity (`measured_at_s`), retrieved from a history of the nominal
  /// state with every later correction added, and fused at the current time
  /// with H = [dp - dt_late dv] for position (the error then was the error now
  /// less the velocity error times the delay). Fixes older than the history
  /// are rejected.
  void FuseGnss(const vehicle::GnssSample& sample) override;
  void FuseMagnetometer(const vehicle::MagnetometerSample& sample) override;

  const NavigationEstimate* navigation() const override { return &navigation_; }
  const HeightEstimate& estimate() const override { return estimate_; }
  const EstimatorStatus& status() const override { return status_; }
  std::string name() const override { return "nav_ekf"; }
  /// Nominal state.
  const Eigen::Quaterniond& attitude() const { return attitude_; }
  const Eigen::Vector3d& velocity_m_s() const { return velocity_; }
  const Eigen::Vector3d& position_m() const { return position_; }
  const Eigen::Vector3d& gyro_bias_rad_s() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias_m_s2() const { return accel_bias_; }
  double terrain_m() const { return terrain_; }
  /// Error-state covariance (as of the last covariance prediction and fusion).
  const Matrix& covariance() const { return P_; }
  bool terrain_initialised() const { return terrain_initialised_; }

 private:
  struct HistoryEntry {
    double time_s = 0.0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< p minus the corrections so far.
    Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< v minus the corrections so far.
  };

  void PredictCovariance();
  /// Scalar update with P H^T = `ph`, H P H^T = `hph`; publishes into
  /// `status` when not null; returns true when fused.
  bool FuseScalar(const Vector& ph, double hph, double innovation, double r, double gate_sigma,
                  AidSourceStatus* status);
  void Inject(const Vector& dx);
  /// Sets t = z - height with the covariance of that relation.
  void ResetTerrain(double height_m, double range_variance);
  /// Nominal p and v at `time_s` with all corrections since; false when older than the history.
  bool StateAt(double time_s, Eigen::Vector3d* position_m, Eigen::Vector3d* velocity_m_s) const;
  void Publish();

  NavigationEkfConfig config_;
  double gravity_m_s2_;
  double min_cos_tilt_;
  double covariance_period_s_;
  Eigen::Quaterniond attitude_ = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  double terrain_ = 0.0;
  Matrix P_ = Matrix::Zero();
  // Covariance prediction accumulators.
  double accumulated_dt_s_ = 0.0;
  Eigen::Vector3d accumulated_delta_velocity_ = Eigen::Vector3d::Zero();  ///< World specific-force increment [m/s].
  // Sums of all corrections injected into p and v (for the GNSS history).
  Eigen::Vector3d position_correction_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_correction_ = Eigen::Vector3d::Zero();
  std::array<HistoryEntry, kHistorySamples> history_{};
  int history_head_ = -1;  ///< Newest entry.
  int history_count_ = 0;
  double time_s_ = 0.0;  ///< Time of the last IMU sample [s].
  Eigen::Vector3d last_rate_ = Eigen::Vector3d::Zero();
  NavigationEstimate navigation_;
  HeightEstimate estimate_;
  EstimatorStatus status_;
  bool attitude_initialised_ = false;
  bool heading_aligned_ = false;   ///< Yaw from a launch state or the magnetometer.
  bool horizontal_aided_ = false;  ///< Horizontal position from a launch state or GNSS.
  bool terrain_initialised_ = false;
  bool altitude_aided_ = false;  ///< An altitude aid (baro, GNSS, reset) has been fused.
  int pending_rejections_ = 0;   ///< Consecutive gated-out range samples.
  double pending_min_m_ = 0.0;   ///< Their smallest height [m].
  double pending_max_m_ = 0.0;   ///< Their largest height [m].
  bool has_previous_range_ = false;
  double previous_height_m_ = 0.0;
  double previous_range_time_s_ = 0.0;
  int unchanged_count_ = 0;            ///< Readings equal to unchanged_range_m_ within the resolution.
  double unchanged_range_m_ = -1.0;    ///< First reading of the current unchanged run [m].
  double unchanged_altitude_m_ = 0.0;  ///< Altitude estimate at its start [m].
  double last_acceleration_m_s2_ = 0.0;
  double filter_alpha_ = 0.0;  ///< Smoothing factor of the last_acceleration_m_s2_ filter at filter_alpha_dt_s_.
  double filter_alpha_dt_s_ = std::numeric_limits<double>::quiet_NaN();  ///< IMU interval it is for [s]; NaN: none yet.
};

}  // namespace ridgeline::gnc
