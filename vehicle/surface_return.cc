#include "vehicle/surface_return.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "world/surface_region.h"

namespace ridgeline::vehicle {

world::RayHit SurfaceReturn::Apply(const world::Ray& ray, const world::RayHit& hit,
                                   const world::WorldGeometry* geometry) {
  const double gap_draw = stream_.Uniform();
  const double depth_draw = stream_.Uniform();
  if (geometry == nullptr || geometry->spec.surfaces.empty() || !hit.hit || ray.direction.z() >= 0.0) return hit;
  const Eigen::Vector3d point = ray.origin_m + hit.range_m * ray.direction;
  const world::SurfaceRegion* region = world::SurfaceRegionAt(geometry->spec.surfaces, point.x(), point.y());
  if (region == nullptr) return hit;
  const double ground_m = geometry->terrain.HeightAt(point.x(), point.y());
  // An obstacle top or side stands above the terrain: the region covers the ground only.
  if (point.z() > ground_m + 1e-6) return hit;
  const double down = -ray.direction.z();
  world::RayHit result = hit;
  if (region->kind == world::SurfaceKind::kWater) {
    const double incidence_deg = std::acos(std::min(1.0, down)) * 180.0 / std::numbers::pi;
    if (incidence_deg <= region->specular_half_angle_deg) {
      ++counts_.water_specular;
      return result;
    }
    ++counts_.water_no_return;
    result.hit = false;
    result.range_m = std::numeric_limits<double>::infinity();
    return result;
  }
  const double entry_m = std::min(ray.origin_m.z(), ground_m + region->canopy_height_m);
  const double depth_m = -region->mean_penetration_m * std::log1p(-depth_draw);
  if (gap_draw < region->ground_return_probability || depth_m >= entry_m - ground_m) {
    ++counts_.canopy_ground;
    return result;
  }
  ++counts_.canopy_returns;
  result.range_m = std::min(hit.range_m, (ray.origin_m.z() - entry_m + depth_m) / down);
  return result;
}

}  // namespace ridgeline::vehicle
