#pragma once
/// @file
/// How one flight ended and what it measured, and the JSON form of that
/// summary (the body of a flight record and of `fly --json`).

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "results/flight_metrics.h"
#include "results/flight_outcome.h"
#include "sim/divergence_monitor.h"

namespace ridgeline::sim {

/// Where and when a flight ended by touching the world.
struct CrashInfo {
  double time_s = 0.0;                                   ///< Simulation time of first contact [s].
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< Centre of mass then, world ENU [m].
};

/// Where and when a flight ended by leaving its world's flyable region
/// (sim/world_extent.h).
struct WorldExitInfo {
  double time_s = 0.0;                                   ///< Simulation time of the first sample outside [s].
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< Centre of mass then, world ENU [m].
};

/// How a flight ended (results/flight_outcome.h; a flight never ends as
/// kInfrastructureError here: that is the runner's record of a flight that
/// did not fly).
using results::FlightOutcome;

/// Outcome and metrics of one flight (Ceres-Summary style).
struct FlightSummary {
  FlightOutcome outcome = FlightOutcome::kCompleted;
  DivergenceReason divergence = DivergenceReason::kNone;  ///< Why it diverged; kNone otherwise.
  double flown_s = 0.0;                                   ///< Simulated time actually flown [s].
  std::optional<CrashInfo> crash;                         ///< Set when outcome is kCrashed.
  std::optional<WorldExitInfo> world_exit;                ///< Set when outcome is kLeftWorld.
  results::FlightMetrics metrics;                         ///< Metrics of the flown trace.
  long range_samples_fused = 0;                           ///< Range differentials fused by the estimator.
  long range_samples_rejected = 0;                        ///< Range differentials gated out.
  std::string estimator_name;                             ///< Estimator flown ("paper_ekf", "raw_range", "nav_ekf").
  long barometer_samples_fused = 0;                       ///< Barometer samples fused by the estimator.
  long barometer_samples_rejected = 0;                    ///< Barometer samples gated out.
  long terrain_resets = 0;                                ///< Terrain-state resets (nav_ekf's accepted terrain steps).
  /// Crash margin [m]: the least signed 3D distance between the collision box
  /// and the world over the flight (negative = penetration), computed while
  /// the vertical clearance is under metrics.clearance_3d_range_m; elsewhere
  /// the vertical clearance stands for it (an upper bound), so the margin is
  /// graded at any height (docs/metrics.md#margins). Not in SummaryToJson.
  double crash_margin_m = 0.0;
  /// Divergence margin [-]: DivergenceMonitor::min_margin() over the flight. Not in SummaryToJson.
  double divergence_margin = 1.0;
};

/// JSON form of a summary (the per-flight record body and `fly --json`).
nlohmann::json SummaryToJson(const FlightSummary& summary);

}  // namespace ridgeline::sim
