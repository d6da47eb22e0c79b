#pragma once
/// @file
/// GNSS aid source of `nav_ekf`: p_x, p_y (R = horizontal accuracy^2) and
/// v_x, v_y, v_z (R = speed accuracy^2), each gated; GNSS height is not
/// fused (the barometer is the height reference, EKF2's default).
///
/// Latency: the innovation is formed against the state at the fix's time
/// of validity (`measured_at_s`), retrieved from the core's history of the
/// nominal state with every later correction added, and fused at the
/// current time with H = [dp - tau dv] for position (the error then was the
/// error now less the velocity error times the delay tau) and H = dv for
/// velocity. Fixes older than the history are rejected. Reset: with no
/// horizontal position yet, position and velocity are set to the fix
/// carried forward by the motion since its time of validity.

#include <Eigen/Core>

#include "core/field_error.h"
#include "gnc/navigation_filter_core.h"
#include "vehicle/gnss.h"

namespace ridgeline::gnc {

struct GnssAidConfig {
  double gnss_gate_sigma = 5.0;           ///< Position and velocity gates (EKF2_GPS_P/V_GATE 5) [sigma].
  bool gnss_latency_compensation = true;  ///< Innovation against the state at the fix's time of validity.

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("gnss_gate_sigma", gnss_gate_sigma);
    visitor.Optional("gnss_latency_compensation", gnss_latency_compensation);
  }
  /// Errors keyed by the field names above.
  FieldErrors Validate() const;
};

class GnssAidSource {
 public:
  explicit GnssAidSource(const GnssAidConfig& config) : config_(config) {}

  /// One fix: ignored without a fix; the reference state at its time of
  /// validity, then Reset (no horizontal position yet) or Update and Fuse of
  /// each component in turn. `status` carries the worst component's
  /// innovation and test ratio; the fix counts as fused when all were.
  void Control(const vehicle::GnssSample& sample, NavigationFilterCore* core, AidSourceStatus* status) const;
  /// Position component `axis` (0: x, 1: y) against the reference
  /// `stored_position_m` (the history's, less later corrections) `delay_s` late.
  static ScalarObservation UpdatePosition(const vehicle::GnssSample& sample, int axis,
                                          const Eigen::Vector3d& stored_position_m, double delay_s,
                                          const NavigationFilterCore& core);
  /// Velocity component `axis` against the reference `stored_velocity_m_s`.
  static ScalarObservation UpdateVelocity(const vehicle::GnssSample& sample, int axis,
                                          const Eigen::Vector3d& stored_velocity_m_s, const NavigationFilterCore& core);
  /// Gated scalar fusion of `observation`; true when fused.
  bool Fuse(const ScalarObservation& observation, NavigationFilterCore* core, AidSourceStatus* status) const;
  /// Horizontal position and velocity set to the fix plus the motion since
  /// the reference state, their covariance to the fix's accuracies; marks
  /// the horizontal position known.
  static void Reset(const vehicle::GnssSample& sample, const Eigen::Vector3d& stored_position_m,
                    const Eigen::Vector3d& stored_velocity_m_s, NavigationFilterCore* core);

 private:
  GnssAidConfig config_;
};

}  // namespace ridgeline::gnc
