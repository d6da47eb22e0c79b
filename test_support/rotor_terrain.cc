#include "test_support/rotor_terrain.h"

#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::vehicle {

std::array<double, 4> RotorHeightsAboveSurface(const VehicleModel& model, const VehicleState& state,
                                               const world::CollisionWorld& world) {
  const std::array<Eigen::Vector3d, 4> rotors = RotorPositionsBody(model);
  std::array<double, 4> heights{};
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d rotor = state.position_m + state.attitude * rotors[i];
    heights[i] = rotor.z() - world.SurfaceHeightAt(rotor.x(), rotor.y());
  }
  return heights;
}

}  // namespace ridgeline::vehicle
