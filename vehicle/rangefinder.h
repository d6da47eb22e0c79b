#pragma once
/// @file
/// Downward laser rangefinder modelled on the Garmin Lidar-Lite v3.

#include <array>

#include "vehicle/sample_clock.h"
#include "vehicle/vehicle_state.h"
#include "world/field_error.h"
#include "world/occupancy_map.h"
#include "world/random_stream.h"

namespace ridgeline::vehicle {

/// Lidar-Lite v3 defaults (Garmin datasheet, field notes): 400 Hz as flown in
/// the paper, +-2.5 cm, 1 cm resolution, 0.05-40 m.
struct RangefinderConfig {
  double rate_hz = 400.0;          ///< Sample rate [Hz].
  double noise_std_m = 0.025;      ///< White range noise, 1 sigma [m].
  double resolution_m = 0.01;      ///< Output quantisation step [m] (0 = none).
  double min_range_m = 0.05;       ///< Shorter returns are flagged invalid [m].
  double max_range_m = 40.0;       ///< Longer (or no) returns are flagged invalid [m].
  /// Sensor position in the body frame FLU [m]; it points along body -z.
  std::array<double, 3> mount_position_body_m{0.0, 0.0, 0.0};

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("noise_std_m", noise_std_m);
    visitor.Optional("resolution_m", resolution_m);
    visitor.Optional("min_range_m", min_range_m);
    visitor.Optional("max_range_m", max_range_m);
    visitor.Optional("mount_position_body_m", mount_position_body_m);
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

  /// Ray the sensor casts from `state`, world frame.
  world::Ray BeamRay(const VehicleState& state) const;

 private:
  RangefinderConfig config_;
  RandomStream noise_;
  SampleClock clock_;
};

}  // namespace ridgeline::vehicle
