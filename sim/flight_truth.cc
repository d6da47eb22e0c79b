#include "sim/flight_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vehicle/quadrotor_dynamics.h"

namespace ridgeline::sim {
namespace {

constexpr double kTruthRayRange_m = 1000.0;
constexpr double kNearbyPad_m = 1.0;  // half size of the nearby-obstacle window [m]

}  // namespace

FlightTruth::FlightTruth(const world::CollisionWorld& collision, const Eigen::Vector3d& collision_half_extents_m)
    : collision_(collision),
      half_extents_m_(collision_half_extents_m),
      grid_low_m_(collision.geometry().terrain.origin_xy_m()),
      grid_high_m_(collision.geometry().terrain.max_xy_m()) {}

double FlightTruth::Clearance(const Eigen::Vector3d& position_m) {
  const world::WorldGeometry& geometry = collision_.geometry();
  const bool over_surface = geometry.flat || (position_m.x() > grid_low_m_.x() && position_m.x() < grid_high_m_.x() &&
                                              position_m.y() > grid_low_m_.y() && position_m.y() < grid_high_m_.y());
  if (over_surface) {
    const double clearance = position_m.z() - SurfaceHeightNear(position_m.x(), position_m.y());
    if (clearance > 0.0 && clearance < kTruthRayRange_m) return clearance;
  }
  world::Ray down;
  down.origin_m = position_m;
  down.direction = -Eigen::Vector3d::UnitZ();
  down.max_range_m = kTruthRayRange_m;
  const world::RayHit hit = collision_.CastRay(down);
  return hit.hit ? hit.range_m : std::numeric_limits<double>::infinity();
}

double FlightTruth::SurfaceBound(double x_low, double y_low, double x_high, double y_high) const {
  const world::WorldGeometry& geometry = collision_.geometry();
  const world::HeightGrid& grid = geometry.terrain;
  const double h = grid.resolution_m();
  const Eigen::Vector2d& origin = grid.origin_xy_m();
  // Nodes of every cell meeting the window (clamped to the grid: beyond it
  // there is no heightfield, and the flat plane is the grid's constant height).
  auto node_range = [h](double low, double high, double origin_m, int nodes, int* first, int* last) {
    *first = std::clamp(static_cast<int>(std::floor((low - origin_m) / h)), 0, nodes - 1);
    *last = std::clamp(static_cast<int>(std::floor((high - origin_m) / h)) + 1, 0, nodes - 1);
  };
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  node_range(x_low, x_high, origin.x(), grid.nx(), &i0, &i1);
  node_range(y_low, y_high, origin.y(), grid.ny(), &j0, &j1);
  double bound = -std::numeric_limits<double>::infinity();
  if (geometry.flat) {
    bound = geometry.spec.ground_height_m;
  } else {
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) bound = std::max(bound, grid.Node(i, j));
    }
  }
  for (const world::Prism& prism : geometry.obstacles) {
    const double r = prism.bounding_radius_m;
    if (prism.center_xy_m.x() + r < x_low || prism.center_xy_m.x() - r > x_high || prism.center_xy_m.y() + r < y_low ||
        prism.center_xy_m.y() - r > y_high) {
      continue;
    }
    bound = std::max(bound, prism.top_z_m);
  }
  return bound;
}

bool FlightTruth::Touches(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& rotation) {
  // World-axis half extents of the rotated box.
  const Eigen::Vector3d reach = rotation.cwiseAbs() * half_extents_m_;
  const double x_low = position_m.x() - reach.x();
  const double x_high = position_m.x() + reach.x();
  const double y_low = position_m.y() - reach.y();
  const double y_high = position_m.y() + reach.y();
  if (!window_valid_ || x_low < window_low_m_.x() || x_high > window_high_m_.x() || y_low < window_low_m_.y() ||
      y_high > window_high_m_.y()) {
    window_low_m_ = Eigen::Vector2d(x_low - kWindowPad, y_low - kWindowPad);
    window_high_m_ = Eigen::Vector2d(x_high + kWindowPad, y_high + kWindowPad);
    window_bound_m_ = SurfaceBound(window_low_m_.x(), window_low_m_.y(), window_high_m_.x(), window_high_m_.y());
    window_valid_ = true;
  }
  if (position_m.z() - reach.z() > window_bound_m_ + kContactMargin) {
    ++contact_tests_skipped_;
    return false;
  }
  ++contact_tests_;
  return collision_.Touches(position_m, rotation, half_extents_m_);
}

}  // namespace ridgeline::sim

namespace ridgeline::sim {

double FlightTruth::SurfaceHeightNear(double x_m, double y_m) {
  if (!nearby_valid_ || !(x_m >= nearby_low_m_.x() && x_m <= nearby_high_m_.x() && y_m >= nearby_low_m_.y() &&
                          y_m <= nearby_high_m_.y())) {
    if (!std::isfinite(x_m) || !std::isfinite(y_m)) return collision_.SurfaceHeightAt(x_m, y_m);
    nearby_low_m_ = Eigen::Vector2d(x_m - kNearbyPad_m, y_m - kNearbyPad_m);
    nearby_high_m_ = Eigen::Vector2d(x_m + kNearbyPad_m, y_m + kNearbyPad_m);
    nearby_.clear();
    for (const world::Prism& prism : collision_.geometry().obstacles) {
      const double r = prism.bounding_radius_m;
      if (prism.center_xy_m.x() + r < nearby_low_m_.x() || prism.center_xy_m.x() - r > nearby_high_m_.x() ||
          prism.center_xy_m.y() + r < nearby_low_m_.y() || prism.center_xy_m.y() - r > nearby_high_m_.y()) {
        continue;
      }
      nearby_.push_back(&prism);
    }
    nearby_valid_ = true;
  }
  // WorldGeometry::SurfaceHeightAt's loop over the pre-selected obstacles
  // (the maximum does not depend on their order).
  const world::WorldGeometry& geometry = collision_.geometry();
  double height = geometry.flat ? geometry.spec.ground_height_m : geometry.terrain.HeightAt(x_m, y_m);
  for (const world::Prism* prism : nearby_) {
    if (prism->top_z_m > height && std::abs(x_m - prism->center_xy_m.x()) <= prism->bounding_radius_m &&
        std::abs(y_m - prism->center_xy_m.y()) <= prism->bounding_radius_m && prism->Contains(x_m, y_m)) {
      height = prism->top_z_m;
    }
  }
  return height;
}

std::array<double, 4> FlightTruth::RotorHeights(const vehicle::VehicleModel& model,
                                                const vehicle::VehicleState& state) {
  const std::array<Eigen::Vector3d, 4> rotors = vehicle::RotorPositionsBody(model);
  std::array<double, 4> heights{};
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d rotor = state.position_m + state.attitude * rotors[i];
    heights[i] = rotor.z() - SurfaceHeightNear(rotor.x(), rotor.y());
  }
  return heights;
}

}  // namespace ridgeline::sim
