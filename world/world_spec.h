#pragma once
/// @file
/// The fixed description of a world: ground, obstacles, extent, map resolution.
///
/// Frame: world ENU, metres. x east (the default along-track direction),
/// y north, z up. The ground is the plane z = ground_height_m.

#include <Eigen/Core>
#include <vector>

#include "world/field_error.h"

namespace ridgeline::world {

/// An axis-aligned box resting on the ground (the paper's carton is one).
struct BoxObstacle {
  Eigen::Vector2d center_xy_m{0.0, 0.0};      ///< Centre of the footprint, world x/y [m].
  Eigen::Vector3d size_m{1.2, 0.8, 0.48};     ///< Edge lengths along x, y, z [m].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("center_xy_m", center_xy_m);
    visitor.Required("size_m", size_m);
  }
  FieldErrors Validate() const;
};

/// A world: flat ground plus box obstacles inside a bounded corridor.
struct WorldSpec {
  double ground_height_m = 0.0;            ///< Height of the ground plane, world z [m].
  std::vector<BoxObstacle> boxes;          ///< Obstacles standing on the ground.
  Eigen::Vector2d x_range_m{-5.0, 25.0};   ///< Corridor extent along world x [m] (min, max).
  Eigen::Vector2d y_range_m{-5.0, 5.0};    ///< Corridor extent along world y [m] (min, max).
  double ceiling_m = 20.0;                 ///< Top of the mapped volume, world z [m].
  double octomap_resolution_m = 0.05;      ///< Voxel edge of the rangefinder's OctoMap [m].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("ground_height_m", ground_height_m);
    visitor.Optional("boxes", boxes);
    visitor.Optional("x_range_m", x_range_m);
    visitor.Optional("y_range_m", y_range_m);
    visitor.Optional("ceiling_m", ceiling_m);
    visitor.Optional("octomap_resolution_m", octomap_resolution_m);
  }
  /// Checks ranges; also refuses maps above kMaxVoxelColumns columns.
  FieldErrors Validate() const;

  /// Upper bound on (extent / resolution)^2 accepted, to bound memory and build time.
  static constexpr double kMaxVoxelColumns = 4.0e7;
};

}  // namespace ridgeline::world
