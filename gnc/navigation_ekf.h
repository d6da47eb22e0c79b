#pragma once
/// @file
/// Navigation EKF `nav_ekf`: an error-state EKF in the PX4 EKF2 style
/// with terrain height as a state, composed as EKF2 is: a filter core
/// (navigation_filter_core.h: nominal state, covariance, strapdown and
/// covariance prediction, scalar fusion K = P H^T / S, P <- P - K S K^T,
/// error injection, the state history) and one aid source per sensor, each
/// with its own state and configuration section and the steps control ->
/// update -> fuse -> reset (state_estimator.h) acting on the core:
///   - range (terrain; stuck detection, terrain reset, kinematic consistency): range_aid_source.h;
///   - barometer (height reference): barometer_aid_source.h;
///   - GNSS (horizontal position and velocity, latency compensated): gnss_aid_source.h;
///   - magnetometer (heading, yaw alignment): magnetometer_aid_source.h.
/// This class routes each sample to its source and publishes the estimate,
/// with the vertical acceleration low-passed at `acceleration_filter_cutoff_hz`.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

#include "core/field_error.h"
#include "gnc/barometer_aid_source.h"
#include "gnc/gnss_aid_source.h"
#include "gnc/magnetometer_aid_source.h"
#include "gnc/navigation_filter_core.h"
#include "gnc/range_aid_source.h"
#include "gnc/state_estimator.h"

namespace ridgeline::gnc {

/// One section per component; the spec's keys are flat (each section visits its own key names).
struct NavigationEkfConfig {
  NavigationFilterCoreConfig core;
  RangeAidConfig range;
  BarometerAidConfig barometer;
  GnssAidConfig gnss;
  MagnetometerAidConfig magnetometer;
  double acceleration_filter_cutoff_hz = 20.0;  ///< Low-pass of the published acceleration [Hz].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    core.VisitFields(visitor);
    range.VisitFields(visitor);
    barometer.VisitFields(visitor);
    gnss.VisitFields(visitor);
    magnetometer.VisitFields(visitor);
    visitor.Optional("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz);
  }
  /// Errors of every section, keyed by the flat field names.
  FieldErrors Validate() const;
};

class NavigationEkf final : public StateEstimator {
 public:
  static constexpr int kStates = NavigationFilterCore::kStates;
  using Vector = NavigationFilterCore::Vector;
  using Matrix = NavigationFilterCore::Matrix;
  /// First index of each error-state block.
  static constexpr int kAttitude = NavigationFilterCore::kAttitude;
  static constexpr int kVelocity = NavigationFilterCore::kVelocity;
  static constexpr int kPosition = NavigationFilterCore::kPosition;
  static constexpr int kGyroBias = NavigationFilterCore::kGyroBias;
  static constexpr int kAccelBias = NavigationFilterCore::kAccelBias;
  static constexpr int kTerrain = NavigationFilterCore::kTerrain;
  static constexpr int kHistorySamples = NavigationFilterCore::kHistorySamples;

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
  /// Latency compensated (gnss_aid_source.h); fixes older than the history are rejected.
  void FuseGnss(const vehicle::GnssSample& sample) override;
  void FuseMagnetometer(const vehicle::MagnetometerSample& sample) override;

  const NavigationEstimate* navigation() const override { return &navigation_; }
  const HeightEstimate& estimate() const override { return estimate_; }
  const EstimatorStatus& status() const override { return status_; }
  std::string name() const override { return "nav_ekf"; }
  /// Nominal state.
  const Eigen::Quaterniond& attitude() const { return core_.attitude(); }
  const Eigen::Vector3d& velocity_m_s() const { return core_.velocity_m_s(); }
  const Eigen::Vector3d& position_m() const { return core_.position_m(); }
  const Eigen::Vector3d& gyro_bias_rad_s() const { return core_.gyro_bias_rad_s(); }
  const Eigen::Vector3d& accel_bias_m_s2() const { return core_.accel_bias_m_s2(); }
  double terrain_m() const { return core_.terrain_m(); }
  /// Error-state covariance (as of the last covariance prediction and fusion).
  const Matrix& covariance() const { return core_.covariance(); }
  bool terrain_initialised() const { return core_.terrain_initialised(); }

 private:
  void Publish();

  double acceleration_filter_cutoff_hz_;
  NavigationFilterCore core_;
  RangeAidSource range_;
  BarometerAidSource barometer_;
  GnssAidSource gnss_;
  MagnetometerAidSource magnetometer_;
  NavigationEstimate navigation_;
  HeightEstimate estimate_;
  EstimatorStatus status_;
  double last_acceleration_m_s2_ = 0.0;
  double filter_alpha_ = 0.0;  ///< Smoothing factor of the last_acceleration_m_s2_ filter at filter_alpha_dt_s_.
  double filter_alpha_dt_s_ = std::numeric_limits<double>::quiet_NaN();  ///< IMU interval it is for [s]; NaN: none yet.
};

}  // namespace ridgeline::gnc
