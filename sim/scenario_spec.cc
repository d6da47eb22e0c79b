#include "sim/scenario_spec.h"

#include <optional>

#include "sim/world_extent.h"
#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::sim {

FieldErrors MissionSpec::Validate() const {
  FieldErrors errors;
  RequireFinite("start_xy_m/0", start_xy_m.x(), &errors);
  RequireFinite("start_xy_m/1", start_xy_m.y(), &errors);
  RequireInRange("heading_deg", heading_deg, -360.0, 360.0, &errors);
  RequireInRange("speed_m_s", speed_m_s, 0.0, 30.0, &errors);
  RequireInRange("set_clearance_m", set_clearance_m, 0.2, 30.0, &errors);
  RequireInRange("duration_s", duration_s, 0.01, limits::kMaxDurationS, &errors);
  return errors;
}

FieldErrors ScenarioSpec::Validate() const {
  FieldErrors errors;
  AppendNested("world", world.Validate(), &errors);
  AppendNested("vehicle", vehicle.Validate(), &errors);
  const double physics_rate = vehicle.integration_rate_hz;
  AppendNested("sensors/rangefinder", sensors.rangefinder.Validate(physics_rate), &errors);
  AppendNested("sensors/imu", sensors.imu.Validate(physics_rate), &errors);
  AppendNested("sensors/barometer", sensors.barometer.Validate(physics_rate), &errors);
  AppendNested("sensors/magnetometer", sensors.magnetometer.Validate(physics_rate), &errors);
  AppendNested("sensors/gnss", sensors.gnss.Validate(physics_rate), &errors);
  AppendNested("mission", mission.Validate(), &errors);
  AppendNested("gnc", gnc.Validate(), &errors);
  AppendNested("metrics", metrics.Validate(), &errors);
  AppendNested("wind", wind.Validate(physics_rate), &errors);
  AppendNested("divergence", divergence.Validate(), &errors);
  if (errors.empty()) {
    RequireWithinLimit("mission/duration_s",
                       FormatValue(mission.duration_s) + " s at vehicle/integration_rate_hz " +
                           FormatValue(vehicle.integration_rate_hz) + " gives physics steps:",
                       mission.duration_s * vehicle.integration_rate_hz, limits::kMaxStepsPerFlight,
                       "kMaxStepsPerFlight", &errors);
    const Eigen::Vector2d& start = mission.start_xy_m;
    if (start.x() < world.x_range_m[0] || start.x() > world.x_range_m[1] || start.y() < world.y_range_m[0] ||
        start.y() > world.y_range_m[1]) {
      errors.push_back({"mission/start_xy_m", "expected a point inside the world's x_range_m and y_range_m"});
    }
    if (const std::optional<world::BuildRegion> region = MissionBuildRegion(*this)) {
      AppendNested("world", world::BuildLimitErrors(world, *region, false), &errors);
    }
    if (!wind.Calm() && !vehicle::HasAirframeDrag(vehicle)) {
      errors.push_back({"wind",
                        "expected vehicle drag (vehicle/drag_linear_n_s_m, drag_quadratic_n_s2_m2 or "
                        "rotor_drag_coefficient) for the wind to act on, found all zero"});
    }
    if (mission.set_clearance_m >= sensors.rangefinder.max_range_m) {
      errors.push_back({"mission/set_clearance_m", "expected less than the rangefinder's max_range_m (" +
                                                       FormatValue(sensors.rangefinder.max_range_m) + "), found " +
                                                       FormatValue(mission.set_clearance_m)});
    }
  }
  return errors;
}

}  // namespace ridgeline::sim
