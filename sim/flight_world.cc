#include "sim/flight_world.h"

#include <optional>

#include "sim/world_extent.h"

namespace ridgeline::sim {

namespace {

std::shared_ptr<const world::WorldGeometry> Build(const ScenarioSpec& scenario, const FlightSeed& seed) {
  const std::optional<world::BuildRegion> region = MissionBuildRegion(scenario);
  return world::BuildWorldGeometry(scenario.world,
                                   world::WorldKey(scenario.world, seed.campaign_seed, seed.flight_index),
                                   region ? &*region : nullptr);
}

}  // namespace

FlightWorld::FlightWorld(const ScenarioSpec& scenario, const FlightSeed& seed)
    : geometry(Build(scenario, seed)), collision(geometry), map(geometry) {}

}  // namespace ridgeline::sim
