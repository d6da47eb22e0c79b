#include "world/occupancy_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ridgeline::world {
namespace {

/// Distance along the ray to where it enters the axis-aligned cube of edge
/// `edge` centred at `center` (slab method), clamped at 0.
double EntryDistance(const Ray& ray, const octomap::point3d& center, double edge) {
  double entry = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double direction = ray.direction[axis];
    if (std::abs(direction) < 1e-15) continue;
    const double low = (static_cast<double>(center(axis)) - 0.5 * edge - ray.origin_m[axis]) / direction;
    const double high = (static_cast<double>(center(axis)) + 0.5 * edge - ray.origin_m[axis]) / direction;
    entry = std::max(entry, std::min(low, high));
  }
  return entry;
}

}  // namespace

OccupancyMap::OccupancyMap(const WorldSpec& spec)
    : tree_(std::make_unique<octomap::OcTree>(spec.octomap_resolution_m)) {
  const double resolution = spec.octomap_resolution_m;
  summary_.resolution_m = resolution;
  const float occupied = tree_->getClampingThresMaxLog();
  // Voxel k spans [k res, (k + 1) res) on each axis. Bounds are converted to
  // indices here rather than with coordToKey, whose multiplication by 1/res
  // misplaces bounds that lie on the grid (4.0 m at 5 cm gives 79.999...); a
  // bound within 1e-6 voxel of a boundary counts as on it. Keys are then
  // taken at voxel centres, far from any rounding.
  constexpr double kSnap = 1e-6;
  auto first_index = [&](double low) { return static_cast<long>(std::floor(low / resolution + kSnap)); };
  auto last_index = [&](double high) { return static_cast<long>(std::ceil(high / resolution - kSnap)) - 1; };

  // Fills every voxel whose interior meets the box [low, high] on each axis:
  // a solid ending exactly on a voxel boundary does not claim the voxel beyond it.
  auto fill = [&](const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
    const Eigen::Vector3<long> from(first_index(low.x()), first_index(low.y()), first_index(low.z()));
    const Eigen::Vector3<long> to(last_index(high.x()), last_index(high.y()), last_index(high.z()));
    for (long kx = from.x(); kx <= to.x(); ++kx) {
      for (long ky = from.y(); ky <= to.y(); ++ky) {
        for (long kz = from.z(); kz <= to.z(); ++kz) {
          const octomap::OcTreeKey key =
              tree_->coordToKey((static_cast<double>(kx) + 0.5) * resolution,
                                (static_cast<double>(ky) + 0.5) * resolution,
                                (static_cast<double>(kz) + 0.5) * resolution);
          tree_->setNodeValue(key, occupied, /*lazy_eval=*/true);
          ++summary_.occupied_voxels;
        }
      }
    }
  };

  // Ground: the one voxel layer just below the plane (the layer containing it
  // when the plane is not on a voxel boundary).
  const double ground = spec.ground_height_m;
  const long ground_layer = last_index(ground);
  const double ground_layer_bottom = static_cast<double>(ground_layer) * resolution;
  fill(Eigen::Vector3d(spec.x_range_m[0], spec.y_range_m[0], ground_layer_bottom),
       Eigen::Vector3d(spec.x_range_m[1], spec.y_range_m[1], ground));
  for (const BoxObstacle& box : spec.boxes) {
    const Eigen::Vector2d half = 0.5 * box.size_m.head<2>();
    fill(Eigen::Vector3d(box.center_xy_m.x() - half.x(), box.center_xy_m.y() - half.y(), ground),
         Eigen::Vector3d(box.center_xy_m.x() + half.x(), box.center_xy_m.y() + half.y(), ground + box.size_m.z()));
  }
  tree_->updateInnerOccupancy();
}

OccupancyMap::~OccupancyMap() = default;

RayHit OccupancyMap::CastRay(const Ray& ray) const {
  const octomap::point3d origin(static_cast<float>(ray.origin_m.x()),
                                static_cast<float>(ray.origin_m.y()),
                                static_cast<float>(ray.origin_m.z()));
  const octomap::point3d direction(static_cast<float>(ray.direction.x()),
                                   static_cast<float>(ray.direction.y()),
                                   static_cast<float>(ray.direction.z()));
  octomap::point3d end;
  if (!tree_->castRay(origin, direction, end, /*ignoreUnknownCells=*/true, ray.max_range_m)) {
    return {false, std::numeric_limits<double>::infinity()};
  }
  const double range = EntryDistance(ray, end, tree_->getResolution());
  if (range > ray.max_range_m) return {false, std::numeric_limits<double>::infinity()};
  return {true, range};
}

}  // namespace ridgeline::world
