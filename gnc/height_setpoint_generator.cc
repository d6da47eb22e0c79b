#include "gnc/height_setpoint_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ridgeline::gnc {

FieldErrors HeightSetpointConfig::Validate() const {
  FieldErrors errors;
  if (mode != "constant_clearance" && mode != "altitude_hold" && mode != "terrain_hold") {
    errors.push_back(
        {"mode", "expected \"constant_clearance\", \"altitude_hold\" or \"terrain_hold\", found \"" + mode + "\""});
  }
  RequirePositive("smoothing_time_constant_s", smoothing_time_constant_s, &errors);
  RequireNonNegative("max_climb_rate_m_s", max_climb_rate_m_s, &errors);
  RequireNonNegative("max_descent_rate_m_s", max_descent_rate_m_s, &errors);
  RequireNonNegative("range_timeout_s", range_timeout_s, &errors);
  if (range_timeout_s > 0.0 && mode != "terrain_hold") {
    errors.push_back({"range_timeout_s",
                      "expected 0 unless mode is \"terrain_hold\" (only the terrain hold watches "
                      "the range), found " +
                          FormatValue(range_timeout_s) + " with mode \"" + mode + "\""});
  }
  if (relock != "current" && relock != "stale") {
    errors.push_back({"relock", "expected \"current\" or \"stale\", found \"" + relock + "\""});
  }
  return errors;
}

HeightSetpointGenerator::HeightSetpointGenerator(const HeightSetpointConfig& config, double set_clearance_m)
    : config_(config),
      mode_(config.mode == "altitude_hold"  ? Mode::kAltitudeHold
            : config.mode == "terrain_hold" ? Mode::kTerrainHold
                                            : Mode::kConstantClearance),
      stale_relock_(config.relock == "stale"),
      set_clearance_m_(set_clearance_m) {}

void HeightSetpointGenerator::NoteRangeSample(bool valid) { valid_range_noted_ = valid_range_noted_ || valid; }

double HeightSetpointGenerator::Update(double altitude_m, double clearance_m, double dt_s) {
  const double terrain = altitude_m - clearance_m;
  if (!started_) {
    started_ = true;
    hold_altitude_m_ = altitude_m;
    smoothed_terrain_m_ = terrain;
    altitude_setpoint_m_ = mode_ == Mode::kAltitudeHold ? altitude_m : terrain + set_clearance_m_;
  }
  if (mode_ == Mode::kTerrainHold && config_.range_timeout_s > 0.0) {
    since_valid_range_s_ = valid_range_noted_ ? 0.0 : since_valid_range_s_ + dt_s;
    if (engaged_ && since_valid_range_s_ > config_.range_timeout_s) {
      engaged_ = false;
    } else if (!engaged_ && valid_range_noted_) {
      engaged_ = true;
      if (stale_relock_) {
        lock_frozen_ = true;
      } else {
        smoothed_terrain_m_ = terrain;
      }
    }
  }
  valid_range_noted_ = false;
  double target = terrain + set_clearance_m_;
  if (mode_ == Mode::kAltitudeHold) {
    target = hold_altitude_m_;
  } else if (mode_ == Mode::kTerrainHold) {
    if (engaged_ && !lock_frozen_) {
      smoothed_terrain_m_ +=
          (1.0 - std::exp(-dt_s / config_.smoothing_time_constant_s)) * (terrain - smoothed_terrain_m_);
    }
    target = smoothed_terrain_m_ + set_clearance_m_;
  }
  const double up =
      config_.max_climb_rate_m_s > 0.0 ? config_.max_climb_rate_m_s * dt_s : std::numeric_limits<double>::infinity();
  const double down = config_.max_descent_rate_m_s > 0.0 ? config_.max_descent_rate_m_s * dt_s
                                                         : std::numeric_limits<double>::infinity();
  altitude_setpoint_m_ = std::clamp(target, altitude_setpoint_m_ - down, altitude_setpoint_m_ + up);
  // Exactly c when nothing limits it (no rounding through z_sp - z + h).
  if (altitude_setpoint_m_ == target && mode_ == Mode::kConstantClearance) return set_clearance_m_;
  return altitude_setpoint_m_ - altitude_m + clearance_m;
}

}  // namespace ridgeline::gnc
