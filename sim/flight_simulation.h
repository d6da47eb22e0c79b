#pragma once
/// @file
/// Flies one flight of a scenario: world, vehicle, sensors, estimator and
/// controllers in one fixed-step loop.
///
/// Loop, per physics step k (t = k dt, dt = 1 / vehicle.integration_rate_hz):
///   1. sensors due at t sample the true state (each from its own stream:
///      "sensors.imu", "sensors.rangefinder", "sensors.barometer");
///   2. on an IMU sample: estimator prediction, then range fusion if a range
///      sample arrived, then the controllers (track -> attitude, height) and
///      the allocator produce new rotor commands (held until the next IMU
///      sample);
///   3. the trace records the step; the crash check tests the vehicle's
///      collision box against the exact world;
///   4. RK4 advances the state.
/// With an estimator that has a navigation estimate (nav_ekf) the attitude
/// and track loops fly on it and the estimator sees only sensors (plus the
/// mission's launch state once); with paper_ekf and raw_range they fly on
/// the true attitude and position (gyro rates for the rate loop), the
/// paper's ideal flight controller. The height loop always uses the
/// estimator's HeightEstimate.

#include <cstdint>
#include <optional>
#include <string>

#include "sim/scenario_spec.h"
#include "results/flight_metrics.h"
#include "results/flight_outcome.h"
#include "results/flight_trace.h"
#include "world/collision_world.h"
#include "world/occupancy_map.h"

namespace ridgeline::sim {

/// Where and when a flight ended by touching the world.
struct CrashInfo {
  double time_s = 0.0;                ///< Simulation time of first contact [s].
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< Centre of mass then, world ENU [m].
};

/// Where and when a flight ended by leaving its world's flyable region
/// (sim/world_extent.h).
struct WorldExitInfo {
  double time_s = 0.0;                ///< Simulation time of the first sample outside [s].
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< Centre of mass then, world ENU [m].
};

/// How a flight ended (results/flight_outcome.h; a flight never ends as
/// kInfrastructureError here: that is the runner's record of a flight that
/// did not fly).
using results::FlightOutcome;

/// Outcome and metrics of one flight (Ceres-Summary style).
struct FlightSummary {
  FlightOutcome outcome = FlightOutcome::kCompleted;
  std::string divergence;                ///< Why it diverged: non_finite | motor_runaway | angular_rate | tilt; "" otherwise.
  double flown_s = 0.0;                  ///< Simulated time actually flown [s].
  std::optional<CrashInfo> crash;        ///< Set when outcome is kCrashed.
  std::optional<WorldExitInfo> world_exit;  ///< Set when outcome is kLeftWorld.
  results::FlightMetrics metrics;        ///< Metrics of the flown trace.
  long range_samples_fused = 0;          ///< Range differentials fused by the estimator.
  long range_samples_rejected = 0;       ///< Range differentials gated out.
  std::string estimator_name;            ///< Estimator flown ("paper_ekf", "raw_range", "nav_ekf").
  long barometer_samples_fused = 0;      ///< Barometer samples fused by the estimator.
  long barometer_samples_rejected = 0;   ///< Barometer samples gated out.
  long terrain_resets = 0;               ///< Terrain-state resets (nav_ekf's accepted terrain steps).
};

/// Identity of a flight's randomness.
struct FlightSeed {
  std::uint64_t campaign_seed = 0;  ///< The campaign's seed.
  std::uint64_t flight_index = 0;   ///< Index of the flight in the campaign.
};

/// The world of one flight: its resolved geometry, the exact (Bullet) view
/// and the rangefinder's map, built from the scenario's world spec with the
/// key WorldKey(spec, campaign seed, flight index).
struct FlightWorld {
  FlightWorld(const ScenarioSpec& scenario, const FlightSeed& seed);
  std::shared_ptr<const world::WorldGeometry> geometry;  ///< Shared by both views.
  world::CollisionWorld collision;                       ///< Exact view: truth and crash checks.
  world::OccupancyMap map;                               ///< Rangefinder view.
};

/// Flies `scenario` (which must be valid) with the random streams of `seed`.
/// When `trace` is not null it receives the full-rate trace (moved out).
FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed,
                        results::FlightTrace* trace = nullptr);

/// The same flight in a world built beforehand (FlightWorld(scenario, seed);
/// the result is identical). For benchmarks that exclude the world build.
FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world,
                        results::FlightTrace* trace = nullptr);

/// JSON form of a summary (the per-flight record body and `fly --json`).
nlohmann::json SummaryToJson(const FlightSummary& summary);

}  // namespace ridgeline::sim
