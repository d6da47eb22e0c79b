#pragma once
/// @file
/// Per-flight terrain-following metrics (definitions in docs/metrics.md).

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/field_error.h"
#include "results/flight_trace.h"

namespace ridgeline::results {

/// Parameters of the metric definitions.
struct FlightMetricsConfig {
  /// A change of the true terrain height under the vehicle larger than this
  /// within step_distance_m along the track is a terrain-step event [m].
  double step_threshold_m = 0.1;
  /// Along-track (horizontal path) distance over which a terrain change is
  /// measured [m]: a heightfield cliff is spread over one grid cell, so this
  /// must be at least the cell (0.1 m by default, 0.2 m on the undulating
  /// campaign) for the cliff to count as the step a box of the same height is.
  double step_distance_m = 0.25;
  /// Settled means |clearance - set clearance| <= this band [m] (about 10% of
  /// the paper's 0.48 m carton, twice the Lidar-Lite's accuracy).
  double settle_band_m = 0.05;
  /// ... continuously for this long [s].
  double settle_hold_s = 0.5;
  /// Clearance floor: time below it is time_below_floor_s [m] (about half the
  /// paper's 1.9 m set clearance; the same default as results::FlightTableOptions).
  double floor_clearance_m = 1.0;
  /// The 3D clearance (closest distance from the vehicle's box to any
  /// surface) is computed only while the vertical clearance is below this,
  /// and searched only this far [m]: it is a near-miss metric, and the query
  /// over a fine heightfield costs ~1 ms.
  double clearance_3d_range_m = 1.0;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("step_threshold_m", step_threshold_m);
    visitor.Optional("step_distance_m", step_distance_m);
    visitor.Optional("settle_band_m", settle_band_m);
    visitor.Optional("settle_hold_s", settle_hold_s);
    visitor.Optional("floor_clearance_m", floor_clearance_m);
    visitor.Optional("clearance_3d_range_m", clearance_3d_range_m);
  }
  FieldErrors Validate() const;
};

/// One terrain step under the track.
struct TerrainStepEvent {
  std::string kind;     ///< "step_up" (terrain rises) or "step_down".
  double time_s = 0.0;  ///< First sample at which the terrain change exceeded the threshold [s].
  double x_m = 0.0;     ///< Vehicle x at that time, world [m].
  double step_m = 0.0;  ///< Signed terrain change over the whole event [m] (> 0 up).
  /// The clearance entered the band for the last time before the next event
  /// (or the end of the flight) and stayed in it for at least settle_hold_s.
  bool settled = false;
  /// Adjustment time: from time_s to that last entry into the band [s];
  /// empty when not settled.
  std::optional<double> adjustment_time_s;
  double overshoot_m = 0.0;  ///< Largest excursion past the set clearance in the step's direction [m], >= 0.
  /// Rise time: from 10% to 90% recovery of the tracking error at time_s
  /// (recovery r = 1 - error / error at time_s) [s]; empty when 90% is not
  /// reached before the next event or the error at time_s is inside the band.
  std::optional<double> rise_time_s;
};

/// Metrics of one flight.
struct FlightMetrics {
  std::vector<TerrainStepEvent> events;  ///< In time order.
  double min_clearance_m = 0.0;          ///< Minimum true clearance [m].
  double rms_tracking_error_m = 0.0;     ///< RMS of clearance - set clearance [m].
  double max_tracking_error_m = 0.0;     ///< Max |clearance - set clearance| [m].
  double motor_saturation_time_s = 0.0;  ///< Time with an allocation at a rotor limit [s].
  double p95_tracking_error_m = 0.0;     ///< 95th percentile (type 7) of |clearance - set clearance| over samples [m].
  double time_below_floor_s = 0.0;       ///< Time with clearance < floor_clearance_m [s].
  /// Estimated minus true height above ground, from the first valid range
  /// sample on: RMS and max of the absolute value [m] (0 when never valid).
  double height_estimate_error_rms_m = 0.0;
  double height_estimate_error_max_m = 0.0;
  /// Minimum 3D clearance (TraceSample::clearance_3d_m) [m]; NaN when no sample has one.
  double min_clearance_3d_m = std::numeric_limits<double>::quiet_NaN();
};

/// How a trace ends.
enum class TraceEnd {
  kFlown,    ///< The flight flew its duration, or stopped without touching anything.
  kContact,  ///< The last sample is the first contact with the world (a crash).
};

/// The per-step values the metrics read, column by column: what a flight
/// records when no trace is asked for (7 doubles and 2 bits a step; a
/// TraceSample is 184 bytes).
struct MetricsSeries {
  std::vector<double> time_s;             ///< [s].
  std::vector<double> x_m;                ///< World x of the centre of mass [m].
  std::vector<double> y_m;                ///< World y of the centre of mass [m].
  std::vector<double> terrain_height_m;   ///< True surface height under the centre of mass [m].
  std::vector<double> clearance_m;        ///< True vertical clearance [m].
  std::vector<double> clearance_3d_m;     ///< 3D clearance; NaN where not computed [m].
  std::vector<double> height_estimate_m;  ///< Estimated height above ground [m].
  std::vector<bool> range_valid;          ///< Latest range sample valid.
  std::vector<bool> motor_saturated;      ///< Allocation hit a rotor limit.

  /// Appends the columns of one step.
  void Append(const TraceSample& sample);
  void Reserve(std::size_t steps);
  std::size_t size() const { return time_s.size(); }
  bool empty() const { return time_s.empty(); }
  /// The columns of every sample of `trace`.
  static MetricsSeries FromTrace(const FlightTrace& trace);
};

/// Computes the metrics of the steps in `series` flown at set clearance
/// `set_clearance_m`; the same as ComputeFlightMetrics of the trace they
/// came from, bit for bit.
FlightMetrics ComputeFlightMetrics(const MetricsSeries& series, double set_clearance_m,
                                   const FlightMetricsConfig& config, TraceEnd end = TraceEnd::kFlown);

/// Computes the metrics of `trace` flown at set clearance `set_clearance_m`.
/// `trace` must be in time order with a fixed step; an empty trace gives zeros.
/// With TraceEnd::kContact the last sample counts with vertical and 3D
/// clearance 0 in every clearance and tracking-error metric (the vehicle
/// touched the world there), so a crashed flight's minimum clearances are 0.
FlightMetrics ComputeFlightMetrics(const FlightTrace& trace, double set_clearance_m, const FlightMetricsConfig& config,
                                   TraceEnd end = TraceEnd::kFlown);

}  // namespace ridgeline::results
