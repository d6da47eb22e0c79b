#pragma once
/// @file
/// Downward laser rangefinder modelled on the Garmin Lidar-Lite v3.

#include <array>
#include <string>

#include "core/field_error.h"
#include "core/random_stream.h"
#include "vehicle/sample_clock.h"
#include "vehicle/sensor_fault.h"
#include "vehicle/surface_return.h"
#include "vehicle/vehicle_state.h"
#include "world/occupancy_map.h"

namespace ridgeline::vehicle {

/// Lidar-Lite v3 defaults (Garmin datasheet): 400 Hz as flown in
/// the paper, +-2.5 cm, 1 cm resolution, 0.05-40 m, 8 mrad divergence.
///
/// Measurement model: r_true = nearest return of the central ray and
/// beam_ring_rays rays on a cone of half-angle divergence/2 about the sensor
/// axis (body -z pitched forward by mount_pitch_deg); r = Q(r_true + offset +
/// n), n ~ N(0, (noise_std_m + noise_std_per_m r_true)^2), Q rounding to the
/// resolution; each ray's hit first passes the world's water and canopy
/// return model (vehicle/surface_return.h); then the faults (spurious return, dropout, stuck) and the
/// range check. Out-of-range or missing returns are reported per
/// out_of_range_report: "invalid" (valid = false, range 0), or as a raw unit
/// does, "zero" (valid = true, range 0), "max" (valid = true, range max) or
/// "alias" (valid = true; a return beyond max, seen up to 2 max, alternates
/// per sample 0, r, 0, r, ... from the first sample of each run beyond max;
/// a missing return or a dropout reads 0).
/// Faults default off; the cone defaults to the single central ray (the cone
/// moves a reading by under 1 cm at the paper's 2 m and costs a ray cast per
/// extra ray; set beam_ring_rays to trace it).
struct RangefinderConfig {
  double rate_hz = 400.0;      ///< Sample rate [Hz].
  double noise_std_m = 0.025;  ///< White range noise, 1 sigma [m].
  double resolution_m = 0.01;  ///< Output quantisation step [m] (0 = none).
  double min_range_m = 0.05;   ///< Shorter returns are flagged invalid [m].
  double max_range_m = 40.0;   ///< Longer (or no) returns are flagged invalid [m].
  /// Sensor position in the body frame FLU [m]; it points along body -z.
  std::array<double, 3> mount_position_body_m{0.0, 0.0, 0.0};
  double latency_s = 0.0;                       ///< Delay from measurement to delivery [s].
  double noise_std_per_m = 0.0;                 ///< Extra noise sigma per metre of range [m/m].
  double beam_divergence_rad = 0.008;           ///< Full cone angle of the beam [rad].
  int beam_ring_rays = 0;                       ///< Rays on the cone besides the central one (0..16) [-].
  double mount_pitch_deg = 0.0;                 ///< Beam axis tilt from body -z toward body +x [deg].
  std::string out_of_range_report = "invalid";  ///< "invalid", "zero", "max" or "alias".
  FaultSchedule dropout;                        ///< Missing return (reported as out of range).
  FaultSchedule spurious;                       ///< Return at a uniformly random range in [min, spurious_max_m].
  /// Top of the spurious band; 0 = max_range_m [m].
  double spurious_max_m = 0.0;
  FaultSchedule stuck;         ///< Output frozen (at the last value, or 0 per stuck_at_zero).
  bool stuck_at_zero = false;  ///< Stuck state reports 0 (Lidar-Lite's stuck-zero) instead of the last value.
  FaultSchedule offset;        ///< Constant offset offset_m added to the range.
  double offset_m = 9.0;       ///< Offset while the offset fault is active (about 9 m, as reported on real units) [m].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("noise_std_m", noise_std_m);
    visitor.Optional("resolution_m", resolution_m);
    visitor.Optional("min_range_m", min_range_m);
    visitor.Optional("max_range_m", max_range_m);
    visitor.Optional("mount_position_body_m", mount_position_body_m);
    visitor.Optional("latency_s", latency_s);
    visitor.Optional("noise_std_per_m", noise_std_per_m);
    visitor.Optional("beam_divergence_rad", beam_divergence_rad);
    visitor.Optional("beam_ring_rays", beam_ring_rays);
    visitor.Optional("mount_pitch_deg", mount_pitch_deg);
    visitor.Optional("out_of_range_report", out_of_range_report);
    visitor.Optional("dropout", dropout);
    visitor.Optional("spurious", spurious);
    visitor.OptionalOmittedAtDefault("spurious_max_m", spurious_max_m, 0.0);
    visitor.Optional("stuck", stuck);
    visitor.Optional("stuck_at_zero", stuck_at_zero);
    visitor.Optional("offset", offset);
    visitor.Optional("offset_m", offset_m);
  }
  /// `physics_rate_hz` bounds the sample rate.
  FieldErrors Validate(double physics_rate_hz) const;
};

/// One rangefinder output.
struct RangeSample {
  double time_s = 0.0;   ///< Sample time [s].
  bool valid = false;    ///< False for no return or a return outside [min, max].
  double range_m = 0.0;  ///< Measured slant range along body -z [m]; 0 when invalid.
};

/// Samples the world's OccupancyMap along the body -z axis. Owns its noise stream.
class Rangefinder {
 public:
  Rangefinder(const RangefinderConfig& config, RandomStream noise);

  /// True when a sample is due at `time_s` (advances the schedule).
  bool Due(double time_s) { return clock_.Due(time_s); }

  /// Measures from `state` against `map` (map must outlive the call).
  RangeSample Sample(const VehicleState& state, const world::OccupancyMap& map);

  /// Ray the sensor casts from `state`, world frame (the beam axis).
  world::Ray BeamRay(const VehicleState& state) const;
  /// Unit beam axis in the body frame FLU (body -z pitched forward by mount_pitch_deg).
  const Eigen::Vector3d& axis_body() const { return directions_body_[0]; }

  /// Counts of fault onsets (random episodes and scheduled samples) so far.
  struct FaultCounts {
    long samples = 0;        ///< Samples taken.
    long dropouts = 0;       ///< Samples lost to the dropout fault.
    long spurious = 0;       ///< Samples replaced by a spurious return.
    long stuck_onsets = 0;   ///< Random stuck episodes started.
    long offset_onsets = 0;  ///< Random offset episodes started.
  };
  const FaultCounts& fault_counts() const { return counts_; }
  /// What the world's water and canopy regions did to the rays so far.
  const SurfaceReturn::Counts& surface_counts() const { return surface_.counts(); }

 private:
  static constexpr int kMaxRingRays = limits::kMaxRingRays;
  /// `beyond_max_m`: the return beyond max_range_m that made the sample invalid, else 0.
  RangeSample Report(RangeSample sample, double beyond_max_m = 0.0);
  /// What the unit reports with no return at all (stuck at zero).
  RangeSample NoReturnReport() const;
  enum class OutOfRange { kInvalid, kZero, kMax, kAlias };

  RangefinderConfig config_;
  RandomStream noise_;
  SampleClock clock_;
  Eigen::Vector3d mount_body_;
  /// Unit ray directions in the body frame: [0] the axis, then the ring.
  std::array<Eigen::Vector3d, kMaxRingRays + 1> directions_body_;
  int ray_count_ = 1;
  FaultProcess dropout_;
  FaultProcess spurious_;
  FaultProcess stuck_;
  FaultProcess offset_;
  RandomStream spurious_range_;
  SurfaceReturn surface_;  ///< Water and canopy returns (world/surface_region.h), stream "surface".
  bool was_stuck_ = false;
  RangeSample stuck_sample_;
  RangeSample last_sample_;
  FaultCounts counts_;
  long alias_run_ = 0;  ///< Consecutive samples with a return beyond max (alias report).
  double spurious_max_m_;
  OutOfRange out_of_range_ = OutOfRange::kInvalid;
};

}  // namespace ridgeline::vehicle
