#pragma once
/// @file
/// Terrain-following setpoint modes: turns the mission's set clearance into
/// the clearance setpoint the height controller tracks.
///
/// Every mode forms an altitude setpoint z_sp (world up), rate-limits it to
/// [-max_descent, +max_climb] (0 = no limit), and hands the controller
///   h_sp = z_sp - z + h      (so h_sp - h = z_sp - z),
/// with z the vehicle altitude and h the estimated clearance; t = z - h is
/// the terrain height under the vehicle.
///   - constant_clearance: z_sp = t + c     (h_sp = c without a rate limit)
///   - altitude_hold:      z_sp = z_0       (altitude when the generator started)
///   - terrain_hold:       z_sp = t_f + c,  t_f' = (t - t_f) / tau (first-order smoothing)

#include <string>

#include "core/field_error.h"

namespace ridgeline::gnc {

struct HeightSetpointConfig {
  std::string mode = "constant_clearance";  ///< "constant_clearance", "altitude_hold" or "terrain_hold".
  double smoothing_time_constant_s = 1.0;   ///< tau of terrain_hold (ArduPilot's 1 s) [s].
  double max_climb_rate_m_s = 0.0;          ///< Rate limit of z_sp upwards; 0 = none [m/s].
  double max_descent_rate_m_s = 0.0;        ///< Rate limit of z_sp downwards; 0 = none [m/s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("mode", mode);
    visitor.Optional("smoothing_time_constant_s", smoothing_time_constant_s);
    visitor.Optional("max_climb_rate_m_s", max_climb_rate_m_s);
    visitor.Optional("max_descent_rate_m_s", max_descent_rate_m_s);
  }
  FieldErrors Validate() const;
};

class HeightSetpointGenerator {
 public:
  HeightSetpointGenerator(const HeightSetpointConfig& config, double set_clearance_m);
  /// Clearance setpoint h_sp [m] given the altitude `altitude_m` and the
  /// estimated clearance `clearance_m`, `dt_s` after the previous call.
  double Update(double altitude_m, double clearance_m, double dt_s);
  double altitude_setpoint_m() const { return altitude_setpoint_m_; }

 private:
  enum class Mode { kConstantClearance, kAltitudeHold, kTerrainHold };
  HeightSetpointConfig config_;
  Mode mode_;  ///< config_.mode parsed once (no string compare per step).
  double set_clearance_m_;
  bool started_ = false;
  double hold_altitude_m_ = 0.0;      ///< z_0 of altitude_hold [m].
  double smoothed_terrain_m_ = 0.0;   ///< t_f of terrain_hold [m].
  double altitude_setpoint_m_ = 0.0;  ///< Rate-limited z_sp [m].
};

}  // namespace ridgeline::gnc
