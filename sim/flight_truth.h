#pragma once
/// @file
/// The flight loop's ground truth per physics step: clearance straight down
/// and the crash (contact) test, answered exactly but without a Bullet query
/// where a cheaper exact answer or a conservative bound exists.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "vehicle/vehicle_model.h"
#include "vehicle/vehicle_state.h"
#include "world/collision_world.h"

namespace ridgeline::sim {

/// Truth queries of one flight against its world (the exact geometry shared
/// with `collision`). Not thread-safe (caches a bound); one per flight.
///
/// Clearance: the first surface along the ray straight down from `p` is the
/// top surface under (p.x, p.y) whenever p lies above it and over the
/// heightfield (obstacles are prisms standing on the lowest terrain under
/// their footprints, so nothing floats), hence
///     clearance = p.z - SurfaceHeightAt(p.x, p.y),
/// exact to double rounding, as is Bullet's ray (tested within 1e-9 m). Points
/// below the surface or off the heightfield fall back to Bullet's rayTest.
///
/// Contact: the collision box at (p, R) with half extents e has the
/// world-axis bounds p +- |R| e. When its lowest point lies more than
/// kContactMargin above the highest terrain node and obstacle top over its
/// footprint (triangles peak at their nodes, so that maximum bounds the
/// surface there), no contact is possible and Bullet's contactTest is
/// skipped; otherwise it decides. The maximum is computed over a window
/// padded by kWindowPad around the footprint and reused while the footprint
/// stays inside it.
///
/// Surface heights (clearance, rotor heights for ground effect) are
/// WorldGeometry::SurfaceHeightAt's answer, bit for bit: the highest of the
/// terrain and the tops of the obstacles whose footprint holds the point,
/// with the obstacles pre-selected by their bounding squares over a window
/// around the vehicle (an obstacle outside it fails SurfaceHeightAt's own
/// bounding-square test for every point inside it).
class FlightTruth {
 public:
  /// Gap [m] between the box and the surface bound below which Bullet decides.
  static constexpr double kContactMargin = 0.01;
  /// Padding [m] of the cached bound window around the box footprint.
  static constexpr double kWindowPad = 0.5;

  /// `collision` must outlive this object.
  FlightTruth(const world::CollisionWorld& collision, const Eigen::Vector3d& collision_half_extents_m);

  /// Range [m] of the exact ray straight down from `position_m` (max range
  /// 1000 m), +infinity when it hits nothing (as CollisionWorld::CastRay).
  double Clearance(const Eigen::Vector3d& position_m);

  /// Same answer as collision.Touches(position_m, rotation, half extents).
  bool Touches(const Eigen::Vector3d& position_m, const Eigen::Matrix3d& rotation);

  /// Same answer as vehicle::RotorHeightsAboveSurface(model, state, collision):
  /// each rotor's height above the surface under it [m].
  std::array<double, 4> RotorHeights(const vehicle::VehicleModel& model, const vehicle::VehicleState& state);

  /// Contact tests handed to Bullet so far (the rest were excluded by the bound).
  long contact_tests() const { return contact_tests_; }
  /// Contact tests excluded by the bound so far.
  long contact_tests_skipped() const { return contact_tests_skipped_; }

 private:
  double SurfaceBound(double x_low, double y_low, double x_high, double y_high) const;
  /// WorldGeometry::SurfaceHeightAt(x, y) over the nearby obstacles only.
  double SurfaceHeightNear(double x_m, double y_m);

  const world::CollisionWorld& collision_;
  Eigen::Vector3d half_extents_m_;
  // Heightfield extent (x, y) [m]; the flat plane extends everywhere.
  Eigen::Vector2d grid_low_m_;
  Eigen::Vector2d grid_high_m_;
  // Cached bound: the highest surface point over the window [m].
  bool window_valid_ = false;
  Eigen::Vector2d window_low_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d window_high_m_ = Eigen::Vector2d::Zero();
  double window_bound_m_ = 0.0;
  // Obstacles whose bounding squares meet the nearby window.
  bool nearby_valid_ = false;
  Eigen::Vector2d nearby_low_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d nearby_high_m_ = Eigen::Vector2d::Zero();
  std::vector<const world::Prism*> nearby_;
  long contact_tests_ = 0;
  long contact_tests_skipped_ = 0;
};

}  // namespace ridgeline::sim
