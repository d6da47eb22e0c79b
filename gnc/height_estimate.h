#pragma once
/// @file
/// What a height estimator publishes to the height controllers and the results.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ridgeline::gnc {

/// Vertical-channel estimate, world ENU (up positive).
struct HeightEstimate {
  double height_above_ground_m = 0.0;       ///< Estimated clearance below the vehicle [m].
  bool height_valid = false;                ///< False until the first valid range sample.
  double vertical_velocity_m_s = 0.0;       ///< Estimated d(z)/dt, world up [m/s].
  double vertical_acceleration_m_s2 = 0.0;  ///< Low-passed d2(z)/dt2 from the accelerometer [m/s^2].
  double vertical_velocity_variance = 0.0;  ///< Filter variance of the velocity [m^2/s^2].
  /// cos(tilt) = body z . world z at the estimate (for tilt compensation) [-].
  double cos_tilt = 1.0;
  /// Estimated altitude, world z [m], when the estimator has one (nav_ekf).
  double altitude_m = 0.0;
  bool altitude_valid = false;  ///< True when altitude_m is an estimate.
};

/// Full navigation estimate of an estimator with attitude, velocity and
/// position states (nav_ekf); the attitude and track loops fly on it.
struct NavigationEstimate {
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< Body FLU -> world ENU.
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();        ///< World ENU [m/s].
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();          ///< World ENU [m].
  /// Gyro rate minus the estimated gyro bias, body FLU [rad/s].
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();
};

/// Per-aid-source fusion diagnostics (PX4 EKF2's estimator_aid_source style).
struct AidSourceStatus {
  double innovation = 0.0;           ///< Last measurement minus prediction.
  double innovation_variance = 0.0;  ///< Its predicted variance.
  double test_ratio = 0.0;           ///< innovation^2 / (gate^2 variance); > 1 rejects.
  bool rejected = false;             ///< True when the last sample was gated out.
  long fused_count = 0;              ///< Samples fused so far.
  long rejected_count = 0;           ///< Samples rejected so far.
};

}  // namespace ridgeline::gnc
