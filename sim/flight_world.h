#pragma once
/// @file
/// The world one flight flies in, built once from the scenario and the
/// flight's seed, and the identity of the flight's randomness.

#include <cstdint>
#include <memory>

#include "sim/scenario_spec.h"
#include "world/collision_world.h"
#include "world/occupancy_map.h"
#include "world/world_geometry.h"

namespace ridgeline::sim {

/// Identity of a flight's randomness.
struct FlightSeed {
  std::uint64_t campaign_seed = 0;  ///< The campaign's seed.
  std::uint64_t flight_index = 0;   ///< Index of the flight in the campaign.
};

/// The world of one flight: its resolved geometry, the exact (Bullet) view
/// and the rangefinder's map, built from the scenario's world spec with the
/// key WorldKey(spec, campaign seed, flight index), over the region
/// MissionBuildRegion(scenario) (sim/world_extent.h): the whole extent, or
/// with world.build "mission_reach" the part the mission can reach.
struct FlightWorld {
  FlightWorld(const ScenarioSpec& scenario, const FlightSeed& seed);
  std::shared_ptr<const world::WorldGeometry> geometry;  ///< Shared by both views.
  world::CollisionWorld collision;                       ///< Exact view: truth and crash checks.
  world::OccupancyMap map;                               ///< Rangefinder view.
};

}  // namespace ridgeline::sim
