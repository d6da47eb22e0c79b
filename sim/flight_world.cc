#include "sim/flight_world.h"

namespace ridgeline::sim {

FlightWorld::FlightWorld(const ScenarioSpec& scenario, const FlightSeed& seed)
    : geometry(world::BuildWorldGeometry(scenario.world,
                                         world::WorldKey(scenario.world, seed.campaign_seed, seed.flight_index))),
      collision(geometry),
      map(geometry) {}

}  // namespace ridgeline::sim
