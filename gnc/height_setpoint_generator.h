#pragma once
/// @file
/// Terrain-following setpoint modes: turns the mission's set clearance into
/// the clearance setpoint the height controller tracks.
///
/// Every mode forms an altitude setpoint z_sp (world up), rate-limits it
/// to [-max_descent, +max_climb] (0 = no limit), and hands the controller
///   h_sp = z_sp - z + h      (so h_sp - h = z_sp - z),
/// with z the vehicle altitude and h the estimated clearance; t = z - h is
/// the terrain height under the vehicle.
///   - constant_clearance: z_sp = t + c     (h_sp = c without a rate limit)
///   - altitude_hold:      z_sp = z_0       (altitude when the generator started)
///   - terrain_hold:       z_sp = t_f + c,  t_f' = (t - t_f) / tau (first-order smoothing)
///
/// Range loss (terrain_hold with range_timeout_s > 0): once no valid range
/// sample has arrived for longer than range_timeout_s the hold is lost and
/// t_f, the hold's lock on the terrain, is frozen (z_sp = t_f + c: altitude
/// hold). At the next valid sample the hold re-engages per relock:
///   - current: t_f = t, the lock re-taken from the terrain under the
///     vehicle; the smoothing goes on from there (h_sp = c again);
///   - stale:   t_f keeps the lock taken before the loss for the rest of the
///     flight, so z_sp = t_lock + c and, over terrain that has risen by
///     Delta since, h_sp = c - Delta.

#include <string>

#include "core/field_error.h"

namespace ridgeline::gnc {

struct HeightSetpointConfig {
  std::string mode = "constant_clearance";  ///< "constant_clearance", "altitude_hold" or "terrain_hold".
  double smoothing_time_constant_s = 1.0;   ///< tau of terrain_hold (ArduPilot's 1 s) [s].
  double max_climb_rate_m_s = 0.0;          ///< Rate limit of z_sp upwards; 0 = none [m/s].
  double max_descent_rate_m_s = 0.0;        ///< Rate limit of z_sp downwards; 0 = none [m/s].
  /// terrain_hold: time without a valid range sample after which the hold is
  /// lost; 0 = range loss not watched (the hold smooths whatever clearance
  /// the estimator gives) [s].
  double range_timeout_s = 0.0;
  /// terrain_hold with range_timeout_s > 0: the lock on re-engagement after
  /// a range loss, "current" (re-taken) or "stale" (the one from before the loss).
  std::string relock = "current";

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("mode", mode);
    visitor.Optional("smoothing_time_constant_s", smoothing_time_constant_s);
    visitor.Optional("max_climb_rate_m_s", max_climb_rate_m_s);
    visitor.Optional("max_descent_rate_m_s", max_descent_rate_m_s);
    visitor.OptionalOmittedAtDefault("range_timeout_s", range_timeout_s, 0.0);
    visitor.OptionalOmittedAtDefault("relock", relock, std::string("current"));
  }
  FieldErrors Validate() const;
};

class HeightSetpointGenerator {
 public:
  HeightSetpointGenerator(const HeightSetpointConfig& config, double set_clearance_m);
  /// Reports one delivered rangefinder sample, `valid` as the sensor flags it.
  void NoteRangeSample(bool valid);
  /// Clearance setpoint h_sp [m] given the altitude `altitude_m` and the
  /// estimated clearance `clearance_m`, `dt_s` after the previous call.
  double Update(double altitude_m, double clearance_m, double dt_s);
  double altitude_setpoint_m() const { return altitude_setpoint_m_; }
  /// False while terrain_hold has lost the range (see range_timeout_s).
  bool engaged() const { return engaged_; }

 private:
  enum class Mode { kConstantClearance, kAltitudeHold, kTerrainHold };
  HeightSetpointConfig config_;
  Mode mode_;  ///< config_.mode parsed once (no string compare per step).
  bool stale_relock_;
  double set_clearance_m_;
  bool started_ = false;
  double hold_altitude_m_ = 0.0;      ///< z_0 of altitude_hold [m].
  double smoothed_terrain_m_ = 0.0;   ///< t_f of terrain_hold [m].
  double altitude_setpoint_m_ = 0.0;  ///< Rate-limited z_sp [m].
  double since_valid_range_s_ = 0.0;  ///< Time since the last valid range sample [s].
  bool valid_range_noted_ = false;    ///< A valid sample arrived since the last Update.
  bool engaged_ = true;
  bool lock_frozen_ = false;  ///< relock stale after a loss: t_f no longer follows t.
};

}  // namespace ridgeline::gnc
