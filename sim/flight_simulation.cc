#include "sim/flight_simulation.h"

namespace ridgeline::sim {

FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed, results::FlightTrace* trace,
                        const FlightOptions& options) {
  const FlightWorld world(scenario, seed);
  return FlyFlight(scenario, seed, world, trace, options);
}

FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world,
                        results::FlightTrace* trace, const FlightOptions& options) {
  Flight flight(scenario, seed, world, options, trace != nullptr ? FlightRecording::kTrace : FlightRecording::kMetrics);
  return flight.Finish(trace);
}

}  // namespace ridgeline::sim
