#pragma once
/// @file
/// Height of each rotor over the terrain directly under it (for ground effect).

#include <array>

#include "vehicle/vehicle_model.h"
#include "vehicle/vehicle_state.h"
#include "world/collision_world.h"

namespace ridgeline::vehicle {

/// For motors 1..4: z of the rotor hub (state position + R r_i) minus
/// world.SurfaceHeightAt(x_i, y_i) [m]; negative when the hub is below the
/// top of a surface it overlaps.
std::array<double, 4> RotorHeightsAboveSurface(const VehicleModel& model, const VehicleState& state,
                                               const world::CollisionWorld& world);

}  // namespace ridgeline::vehicle
