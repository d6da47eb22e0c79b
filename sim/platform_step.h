#pragma once
/// @file
/// The paper's Table 3 step on the nonlinear simulation: a scenario flown off
/// a platform, so the full model (sensors, estimator, controllers, motors)
/// answers a clearance step of the platform's height.

#include <cstdint>

#include "gnc/height_loop_analysis.h"
#include "sim/flight_world.h"
#include "sim/scenario_spec.h"

namespace ridgeline::sim {

/// Height of the platform, and so of the clearance step [m].
inline constexpr double kPlatformStepHeightM = 3.0;

/// `scenario` flown off a kPlatformStepHeightM high platform (3 m x 4 m,
/// centred 1 m behind the start, so its edge is 1 s ahead at 0.5 m/s), set
/// clearance 3 m, for 41 s over a 28 m corridor. From the sample where the
/// terrain below falls under half the platform height on, the response is
/// y = (c + H - clearance) / H with final value 1; its metrics are returned.
gnc::StepResponseMetrics PlatformStepResponse(const ScenarioSpec& scenario, const FlightSeed& seed);

}  // namespace ridgeline::sim
