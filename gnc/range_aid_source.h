#pragma once
/// @file
/// Range aid source of `nav_ekf` (terrain): clearance from the rangefinder,
/// fused into p_z and the terrain state t of a NavigationFilterCore.
///
/// Control: rejects invalid samples, ranges outside [min, max), tilt beyond
/// max_tilt and stuck readings (unchanged within the resolution for
/// `stuck_samples` samples while the altitude estimate moved by
/// `stuck_motion_m`). Update: h = range cos(tilt),
/// H = dp_z - dt - (h / cos(tilt)) (b x e_z) . dtheta (b = body z in the
/// world: a tilt error changes cos(tilt)),
/// R = sigma_r^2 + res^2/12 + (scale_error range)^2. Fuse: innovation gate.
/// Reset: `terrain_reset_samples` consecutive gated-out samples that agree
/// within `terrain_reset_spread_m` are a terrain step (a box edge):
/// t <- p_z - h, P re-derived, the vehicle states untouched. Kinematic
/// consistency: range rate against v_z, test ratio low-passed (1 s); with
/// kinematic_consistency_gating the range latches inconsistent when the
/// low-passed ratio reaches 1 and is not fused until it is consistent again
/// (PX4 EKF2's RangeFinderConsistencyCheck): the low-passed ratio below 1,
/// the sample's ratio below 1, |v_z| > kinematic_recovery_min_speed_m_s (0:
/// no speed condition) and
/// more than kinematic_recovery_time_s since the last inconsistent sample.

#include "core/field_error.h"
#include "gnc/navigation_filter_core.h"
#include "gnc/state_estimator.h"
#include "vehicle/rangefinder.h"

namespace ridgeline::gnc {

struct RangeAidConfig {
  double range_noise_std_m = 0.025;           ///< sigma_r (Lidar-Lite accuracy) [m].
  double range_resolution_m = 0.01;           ///< Quantisation [m].
  double range_scale_error = 0.01;            ///< Scale error (PX4 EKF2_RNG_SFE 0.01) [m/m].
  double range_gate_sigma = 5.0;              ///< Innovation gate (PX4 EKF2_RNG_GATE 5) [sigma].
  double min_range_m = 0.05;                  ///< Shorter ranges rejected [m].
  double max_range_m = 40.0;                  ///< Ranges at or beyond this rejected (a unit's "max" report) [m].
  double max_tilt_deg = 45.0;                 ///< Samples beyond this tilt rejected (PX4: cos 0.7071) [deg].
  int terrain_reset_samples = 8;              ///< Consecutive agreeing rejections that reset t [-].
  double terrain_reset_spread_m = 0.15;       ///< Their max - min must stay within this [m].
  double kinematic_gate_sigma = 5.0;          ///< Gate of the range-rate consistency test [sigma].
  int stuck_samples = 20;                     ///< Unchanged readings before a stuck check (drivers: 20) [-].
  double stuck_motion_m = 0.05;               ///< Altitude change over them that makes them stuck [m].
  bool kinematic_consistency_gating = false;  ///< Do not fuse the range while it is inconsistent [-].
  double kinematic_recovery_time_s = 1.0;     ///< Least time since the last inconsistent sample (PX4: 1 s) [s].
  double kinematic_recovery_min_speed_m_s =
      0.5;  ///< |v_z| needed to declare consistency (PX4: 0.5 m/s; 0: none) [m/s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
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
    visitor.OptionalOmittedAtDefault("kinematic_consistency_gating", kinematic_consistency_gating, false);
    visitor.OptionalOmittedAtDefault("kinematic_recovery_time_s", kinematic_recovery_time_s, 1.0);
    visitor.OptionalOmittedAtDefault("kinematic_recovery_min_speed_m_s", kinematic_recovery_min_speed_m_s, 0.5);
  }
  /// Errors keyed by the field names above.
  FieldErrors Validate() const;
};

class RangeAidSource {
 public:
  explicit RangeAidSource(const RangeAidConfig& config);

  /// One sample, `cos_tilt` = body z . world z: control, then the first
  /// valid sample sets the terrain (Reset), later ones Update and Fuse, and
  /// the agreeing rejections reset the terrain. Publishes into
  /// `status->range`, `range_stuck_rejections`, `terrain_resets` and
  /// `range_kinematic_test_ratio`.
  void Control(const vehicle::RangeSample& range, double cos_tilt, NavigationFilterCore* core, EstimatorStatus* status);
  /// Observation of clearance `height_m` [m] at `cos_tilt`, with measurement variance `r` [m^2].
  static ScalarObservation Update(double height_m, double cos_tilt, double r, const NavigationFilterCore& core);
  /// Gated scalar fusion of `observation`; true when fused.
  bool Fuse(const ScalarObservation& observation, NavigationFilterCore* core, AidSourceStatus* status) const;
  /// Terrain reset t = z - height with the covariance of that relation
  /// (Var t = P_zz + r, Cov(t, x_i) = Cov(z, x_i)); marks the terrain known.
  static void Reset(double height_m, double r, NavigationFilterCore* core);

  /// R = sigma_r^2 + res^2/12 + (scale_error range)^2 [m^2].
  double MeasurementVariance(double range_m) const;
  /// Consecutive gated-out samples that agree so far.
  int pending_rejections() const { return pending_rejections_; }

 private:
  /// Usable sample (valid, in the limits, tilt, not stuck); counts a rejection otherwise.
  bool Usable(const vehicle::RangeSample& range, double cos_tilt, const NavigationFilterCore& core,
              EstimatorStatus* status);
  void CheckKinematics(double time_s, double height_m, double r, const NavigationFilterCore& core,
                       EstimatorStatus* status);
  void Reject(AidSourceStatus* status);

  RangeAidConfig config_;
  double min_cos_tilt_;
  int pending_rejections_ = 0;  ///< Consecutive gated-out range samples.
  double pending_min_m_ = 0.0;  ///< Their smallest height [m].
  double pending_max_m_ = 0.0;  ///< Their largest height [m].
  bool has_previous_range_ = false;
  double previous_height_m_ = 0.0;
  double previous_range_time_s_ = 0.0;
  int unchanged_count_ = 0;            ///< Readings equal to unchanged_range_m_ within the resolution.
  double unchanged_range_m_ = -1.0;    ///< First reading of the current unchanged run [m].
  double unchanged_altitude_m_ = 0.0;  ///< Altitude estimate at its start [m].
  double last_inconsistent_s_ = 0.0;   ///< Time of the last sample with the low-passed ratio >= 1 [s].
};

}  // namespace ridgeline::gnc
