#pragma once
/// @file
/// Interface of the height estimators (`paper_ekf`, `raw_range`, `nav_ekf`).
///
/// One call per aid source, PX4 EKF2 aid_sources style: each Fuse* runs the
/// same steps for its source: control (is the sample usable: valid, in
/// range, tilt), update (innovation and its variance), fuse (gate on the
/// test ratio, then the Kalman update or a rejection) and reset (when the
/// source says the state is wrong, e.g. a terrain step); the outcome is
/// published in the source's AidSourceStatus.

#include <Eigen/Core>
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
  long terrain_resets = 0;      ///< Terrain-state resets (accepted terrain steps).
  /// Kinematic consistency of range rate against the vertical velocity
  /// (low-passed test ratio, 1 s time constant); > 1 flags inconsistency.
  double range_kinematic_test_ratio = 0.0;
};

class HeightEstimator {
 public:
  virtual ~HeightEstimator() = default;
  /// Prediction from one IMU sample; `body_to_world` rotates the specific force.
  virtual void Predict(const vehicle::ImuSample& imu, const Eigen::Matrix3d& body_to_world, double dt_s) = 0;
  /// Range aid; `cos_tilt` = body z . world z at the sample.
  virtual void FuseRange(const vehicle::RangeSample& range, double cos_tilt) = 0;
  virtual void FuseBarometer(const vehicle::BarometerSample& /*sample*/) {}
  virtual void FuseGnss(const vehicle::GnssSample& /*sample*/) {}
  virtual void FuseMagnetometer(const vehicle::MagnetometerSample& /*sample*/) {}
  virtual const HeightEstimate& estimate() const = 0;
  virtual const EstimatorStatus& status() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace ridgeline::gnc
