#pragma once
/// @file
/// One flight's complete description: world, vehicle, sensors, mission, GNC.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "gnc/gnc_config.h"
#include "results/flight_metrics.h"
#include "sim/divergence_monitor.h"
#include "vehicle/barometer.h"
#include "vehicle/gnss.h"
#include "vehicle/imu.h"
#include "vehicle/magnetometer.h"
#include "vehicle/rangefinder.h"
#include "vehicle/vehicle_model.h"
#include "vehicle/wind_model.h"
#include "world/world_spec.h"

namespace ridgeline::sim {

/// What the vehicle is asked to do. All fields are required in a spec.
struct MissionSpec {
  Eigen::Vector2d start_xy_m{0.0, 0.0};  ///< Start point, world x/y [m].
  double heading_deg = 0.0;              ///< Track direction from world +x toward +y [deg].
  double speed_m_s = 0.5;                ///< Ground speed along the track [m/s].
  double set_clearance_m = 1.9;          ///< Height to hold above the surface below [m].
  double duration_s = 20.0;              ///< Flight length [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("start_xy_m", start_xy_m);
    visitor.Required("heading_deg", heading_deg);
    visitor.Required("speed_m_s", speed_m_s);
    visitor.Required("set_clearance_m", set_clearance_m);
    visitor.Required("duration_s", duration_s);
  }
  FieldErrors Validate() const;
};

/// The sensors on board (each draws from its own seeded stream).
struct SensorsSpec {
  vehicle::RangefinderConfig rangefinder;
  vehicle::ImuConfig imu;
  vehicle::BarometerConfig barometer;
  vehicle::MagnetometerConfig magnetometer;
  vehicle::GnssConfig gnss;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rangefinder", rangefinder);
    visitor.Optional("imu", imu);
    visitor.Optional("barometer", barometer);
    visitor.Optional("magnetometer", magnetometer);
    visitor.Optional("gnss", gnss);
  }
};

/// A scenario: `world` and `mission` are required, the other sections
/// default to the paper's vehicle, datasheet-class sensors (vehicle/*.h) and
/// the paper's GNC.
struct ScenarioSpec {
  world::WorldSpec world;
  vehicle::VehicleModel vehicle;
  SensorsSpec sensors;
  MissionSpec mission;
  gnc::GncConfig gnc;
  results::FlightMetricsConfig metrics;
  vehicle::WindConfig wind;     ///< Mean wind, turbulence, gusts (aero coefficients live in `vehicle`).
  DivergenceLimits divergence;  ///< When the flight counts as diverged (sim/divergence_monitor.h).

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("world", world);
    visitor.Optional("vehicle", vehicle);
    visitor.Optional("sensors", sensors);
    visitor.Required("mission", mission);
    visitor.Optional("gnc", gnc);
    visitor.Optional("metrics", metrics);
    visitor.Optional("wind", wind);
    visitor.Optional("divergence", divergence);
  }
  /// Every section's Validate() plus cross-section checks (sensor rates
  /// against the physics rate, the start inside the world).
  FieldErrors Validate() const;
};

}  // namespace ridgeline::sim
