#pragma once
/// @file
/// Interface of the state estimators (`paper_ekf`, `raw_range`, `nav_ekf`):
/// the height estimate every one gives the height loop, and the navigation
/// estimate of those with navigation states (nav_ekf).
///
/// One call per aid source, PX4 EKF2 aid_sources style: each Fuse* runs the
/// same steps for its source: control (is the sample usable: valid, in
/// range, tilt), update (innovation and its variance), fuse (gate on the
/// test ratio, then the Kalman update or a rejection) and reset (when the
/// source says the state is wrong, e.g. a terrain step); the outcome is
/// published in the source's AidSourceStatus.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "gnc/height_estimate.h"
#include "vehicle/barometer.h"
#include "vehicle/gnss.h"
#include "vehicle/imu.h"
#include "vehicle/magnetometer.h"
#include "vehicle/rangefinder.h"

namespace ridgeline::gnc {

/// Diagnostics of every aid source.
struct EstimatorStatus {
  AidSourceStatus range;
  AidSourceStatus barometer;
  AidSourceStatus gnss;
  AidSourceStatus magnetometer;
  long terrain_resets = 0;          ///< Terrain-state resets (accepted terrain steps).
  long range_stuck_rejections = 0;  ///< Range samples rejected as stuck (unchanged while moving).
  /// Kinematic consistency of range rate against the vertical velocity
  /// (low-passed test ratio, 1 s time constant); > 1 flags inconsistency.
  double range_kinematic_test_ratio = 0.0;
  /// False while the consistency gating (RangeAidConfig::kinematic_consistency_gating)
  /// holds range aiding off; always true without it.
  bool range_kinematically_consistent = true;
  long range_inconsistent_rejections = 0;  ///< Range samples not fused because the range was inconsistent.
  long range_inconsistent_onsets = 0;      ///< Times the range became inconsistent.
};

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  /// The attitude (body -> world) the next Predict rotates the specific force
  /// by, for an estimator without attitude states (paper_ekf): the flight
  /// controller's attitude; identity until set. Estimators with navigation
  /// states (nav_ekf) and without a prediction (raw_range) ignore it.
  virtual void SetExternalAttitude(const Eigen::Matrix3d& /*body_to_world*/) {}
  /// Prediction from one IMU sample, `dt_s` [s] after the previous one.
  virtual void Predict(const vehicle::ImuSample& imu, double dt_s) = 0;
  /// Range aid; `cos_tilt` = body z . world z at the sample (the caller
  /// passes the estimator's own tilt when it has a navigation estimate).
  virtual void FuseRange(const vehicle::RangeSample& range, double cos_tilt) = 0;
  virtual void FuseBarometer(const vehicle::BarometerSample& /*sample*/) {}
  virtual void FuseGnss(const vehicle::GnssSample& /*sample*/) {}
  virtual void FuseMagnetometer(const vehicle::MagnetometerSample& /*sample*/) {}
  /// Hands over the launch state of a flight (position and velocity world
  /// ENU [m], [m/s], attitude body -> world) to an estimator with navigation
  /// states, with the uncertainty of its configuration; others ignore it.
  virtual void InitialiseNavigation(const Eigen::Vector3d& /*position_m*/, const Eigen::Vector3d& /*velocity_m_s*/,
                                    const Eigen::Quaterniond& /*attitude*/) {}
  /// Navigation estimate (attitude, velocity, position, rate), or nullptr for
  /// estimators of the vertical channel only (paper_ekf, raw_range). The
  /// pointer stays valid for the estimator's life and follows every update.
  virtual const NavigationEstimate* navigation() const { return nullptr; }
  virtual const HeightEstimate& estimate() const = 0;
  virtual const EstimatorStatus& status() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace ridgeline::gnc
