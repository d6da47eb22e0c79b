#pragma once
/// @file
/// Ray queries against a world representation.

#include <Eigen/Core>

namespace ridgeline::world {

/// A ray from `origin_m` along the unit vector `direction`, world frame.
struct Ray {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();     ///< Start point, world ENU [m].
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  ///< Unit direction, world ENU.
  double max_range_m = 40.0;                              ///< Longest distance searched [m].
};

/// Result of a ray query. `hit == false` means nothing within max_range_m;
/// range_m is then +infinity.
struct RayHit {
  bool hit = false;      ///< True when a surface lies within the ray's range.
  double range_m = 0.0;  ///< Distance from origin to the first surface along the ray [m].
};

}  // namespace ridgeline::world
