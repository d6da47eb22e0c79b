#pragma once
/// @file
/// Flies one flight of a scenario to its end: the world built for the
/// flight's seed (sim/flight_world.h), then the staged physics step of
/// sim/flight.h until a check ends the flight, then the metrics
/// (sim/flight_summary.h).

#include "results/flight_trace.h"
#include "sim/flight.h"
#include "sim/flight_deadline.h"
#include "sim/flight_summary.h"
#include "sim/flight_world.h"
#include "sim/scenario_spec.h"

namespace ridgeline::sim {

/// Flies `scenario` (which must be valid) with the random streams of `seed`.
/// When `trace` is not null it receives the full-rate trace (moved out).
/// @throws FlightDeadlineExceeded, FlightStopped as `options` asks.
FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed, results::FlightTrace* trace = nullptr,
                        const FlightOptions& options = {});

/// The same flight in a world built beforehand (FlightWorld(scenario, seed);
/// the result is identical). For benchmarks that exclude the world build.
FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world,
                        results::FlightTrace* trace = nullptr, const FlightOptions& options = {});

}  // namespace ridgeline::sim
