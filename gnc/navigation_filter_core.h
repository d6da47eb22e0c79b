#pragma once
/// @file
/// Filter core of `nav_ekf` (the PX4 EKF2 split: the core here, one aid
/// source per sensor beside it): nominal state, error-state covariance,
/// strapdown prediction, covariance prediction, scalar fusion, error
/// injection and the state history the GNSS source uses for its latency.
///
/// Nominal state: attitude q (body FLU -> world ENU), velocity v and
/// position p (world ENU), gyro bias b_g and accelerometer bias b_a (body),
/// terrain height t under the vehicle; clearance h = p_z - t.
/// Error state (16): dx = [dtheta, dv, dp, db_g, db_a, dt] with the attitude
/// error in the world frame, q_true = Exp(dtheta) q.
/// Fixed-size Eigen throughout, no allocation per step.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/field_error.h"
#include "gnc/height_estimate.h"
#include "vehicle/imu.h"

namespace ridgeline::gnc {

/// Process noise, initial uncertainty and covariance rate of the core.
struct NavigationFilterCoreConfig {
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
  }
  /// Errors keyed by the field names above.
  FieldErrors Validate() const;
};

class NavigationFilterCore {
 public:
  static constexpr int kStates = 16;
  using Vector = Eigen::Matrix<double, kStates, 1>;
  using Matrix = Eigen::Matrix<double, kStates, kStates>;
  /// First index of each error-state block.
  enum Index { kAttitude = 0, kVelocity = 3, kPosition = 6, kGyroBias = 9, kAccelBias = 12, kTerrain = 15 };
  static constexpr int kZ = kPosition + 2;    ///< p_z.
  static constexpr int kVz = kVelocity + 2;   ///< v_z.
  static constexpr int kYaw = kAttitude + 2;  ///< dtheta_z (world).
  /// IMU samples kept for the GNSS latency (0.512 s at 1 kHz).
  static constexpr int kHistorySamples = 512;

  /// Zero state, level attitude not yet set; P = diag(tilt^2, tilt^2, 1,
  /// v^2, alt^2 (position and terrain), b_g^2, b_a^2) of `config`.
  NavigationFilterCore(const NavigationFilterCoreConfig& config, double gravity_m_s2);

  /// Launch state with the configured uncertainty (heading, horizontal
  /// position); marks attitude, heading, horizontal position and altitude
  /// as known and the terrain as unknown.
  void InitialiseNavigation(const Eigen::Vector3d& position_m, const Eigen::Vector3d& velocity_m_s,
                            const Eigen::Quaterniond& attitude);
  /// Sets p_z and v_z with standard deviations [m], [m/s], decorrelated
  /// from the rest; marks the altitude as known.
  void ResetVertical(double altitude_m, double altitude_std_m, double velocity_m_s, double velocity_std_m_s);

  /// Strapdown (every IMU sample, dt): w = w_m - b_g, f = f_m - b_a,
  ///   q <- q Exp(w dt), a = R (f + w dt x f / 2) - g e_z (mid-interval),
  ///   p <- p + v dt + a dt^2/2, v <- v + a dt;
  /// stores p, v (less the corrections so far) in the history and predicts
  /// the covariance once `1 / covariance_rate_hz` has accumulated. Before
  /// any attitude the first sample levels it from the specific force
  /// (roll, pitch; yaw 0).
  void Predict(const vehicle::ImuSample& imu, double dt_s);

  /// Scalar update with P H^T = `ph`, H P H^T = `hph`, innovation y and
  /// measurement variance `r`: S = hph + r, test ratio y^2 / (gate^2 S);
  /// when <= 1, K = P H^T / S, dx = K y injected, P <- P - K S K^T.
  /// Publishes into `status` when not null; returns true when fused.
  bool FuseScalar(const Vector& ph, double hph, double innovation, double r, double gate_sigma,
                  AidSourceStatus* status);
  /// Adds an error-state correction to the nominal state: q <- Exp(dtheta) q, the rest additively.
  void Inject(const Vector& dx);
  /// Nominal p and v at `time_s` with all corrections since (linear
  /// interpolation in the history); false when older than the history.
  bool StateAt(double time_s, Eigen::Vector3d* position_m, Eigen::Vector3d* velocity_m_s) const;

  /// Sets the attitude (normalised) and its rotation matrix.
  void SetAttitude(const Eigen::Quaterniond& attitude);
  Eigen::Vector3d& mutable_velocity_m_s() { return velocity_; }
  Eigen::Vector3d& mutable_position_m() { return position_; }
  double& mutable_terrain_m() { return terrain_; }
  Matrix& mutable_covariance() { return P_; }

  const Eigen::Quaterniond& attitude() const { return attitude_; }
  /// Body -> world rotation of attitude().
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& velocity_m_s() const { return velocity_; }
  const Eigen::Vector3d& position_m() const { return position_; }
  const Eigen::Vector3d& gyro_bias_rad_s() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias_m_s2() const { return accel_bias_; }
  double terrain_m() const { return terrain_; }
  /// Error-state covariance (as of the last covariance prediction and fusion).
  const Matrix& covariance() const { return P_; }
  /// Sums of all corrections injected into p and v [m], [m/s].
  const Eigen::Vector3d& position_correction_m() const { return position_correction_; }
  const Eigen::Vector3d& velocity_correction_m_s() const { return velocity_correction_; }
  /// Time of the last IMU sample [s].
  double time_s() const { return time_s_; }
  /// Bias-corrected rate of the last IMU sample (body) [rad/s].
  const Eigen::Vector3d& angular_velocity_rad_s() const { return last_rate_; }
  /// World acceleration a of the last IMU sample [m/s^2].
  const Eigen::Vector3d& acceleration_m_s2() const { return last_acceleration_; }

  /// Which parts of the state have been set by an aid or a launch state.
  bool attitude_initialised() const { return attitude_initialised_; }
  bool heading_aligned() const { return heading_aligned_; }
  bool horizontal_aided() const { return horizontal_aided_; }
  bool altitude_aided() const { return altitude_aided_; }
  bool terrain_initialised() const { return terrain_initialised_; }
  void set_heading_aligned() { heading_aligned_ = true; }
  void set_horizontal_aided() { horizontal_aided_ = true; }
  void set_altitude_aided() { altitude_aided_ = true; }
  void set_terrain_initialised() { terrain_initialised_ = true; }

 private:
  struct HistoryEntry {
    double time_s = 0.0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< p minus the corrections so far.
    Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< v minus the corrections so far.
  };

  void PredictCovariance();

  NavigationFilterCoreConfig config_;
  double gravity_m_s2_;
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
  Eigen::Vector3d position_correction_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_correction_ = Eigen::Vector3d::Zero();
  std::array<HistoryEntry, kHistorySamples> history_{};
  int history_head_ = -1;  ///< Newest entry.
  int history_count_ = 0;
  double time_s_ = 0.0;
  Eigen::Vector3d last_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_acceleration_ = Eigen::Vector3d::Zero();
  bool attitude_initialised_ = false;
  bool heading_aligned_ = false;   ///< Yaw from a launch state or the magnetometer.
  bool horizontal_aided_ = false;  ///< Horizontal position from a launch state or GNSS.
  bool terrain_initialised_ = false;
  bool altitude_aided_ = false;  ///< An altitude aid (baro, launch state, vertical reset) has set p_z.
};

/// One scalar measurement for NavigationFilterCore::FuseScalar.
struct ScalarObservation {
  NavigationFilterCore::Vector ph = NavigationFilterCore::Vector::Zero();  ///< P H^T.
  double hph = 0.0;                                                        ///< H P H^T.
  double innovation = 0.0;                                                 ///< Measurement minus prediction.
  double variance = 0.0;                                                   ///< R.
};

}  // namespace ridgeline::gnc
