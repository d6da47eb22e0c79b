#include "world/world_spec.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace ridgeline::world {
namespace {

void RequireIntInRange(const std::string& path, int value, int low, int high, FieldErrors* errors) {
  if (value < low || value > high) {
    errors->push_back({path, "expected an integer in [" + std::to_string(low) + ", " + std::to_string(high) +
                                 "], found " + std::to_string(value)});
  }
}

void RequireInterval(const std::string& path, const Eigen::Vector2d& range, FieldErrors* errors) {
  if (!(range.allFinite() && range[1] >= range[0])) {
    errors->push_back({path, "expected [min, max] with max >= min, found [" + FormatValue(range[0]) + ", " +
                                 FormatValue(range[1]) + "]"});
  }
}

template <class T>
void ValidateEach(const std::string& name, const std::vector<T>& items, FieldErrors* errors) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    AppendNested(name + "/" + std::to_string(i), items[i].Validate(), errors);
  }
}

}  // namespace

FieldErrors BoxObstacle::Validate() const {
  FieldErrors errors;
  RequireFinite("center_xy_m/0", center_xy_m.x(), &errors);
  RequireFinite("center_xy_m/1", center_xy_m.y(), &errors);
  for (int axis = 0; axis < 3; ++axis) {
    RequirePositive("size_m/" + std::to_string(axis), size_m[axis], &errors);
  }
  RequireFinite("yaw_deg", yaw_deg, &errors);
  return errors;
}

FieldErrors WallObstacle::Validate() const {
  FieldErrors errors;
  for (int axis = 0; axis < 2; ++axis) {
    RequireFinite("start_xy_m/" + std::to_string(axis), start_xy_m[axis], &errors);
    RequireFinite("end_xy_m/" + std::to_string(axis), end_xy_m[axis], &errors);
  }
  if (errors.empty() && (end_xy_m - start_xy_m).norm() <= 0.0) {
    errors.push_back({"end_xy_m", "expected a point different from start_xy_m"});
  }
  RequirePositive("thickness_m", thickness_m, &errors);
  RequirePositive("height_m", height_m, &errors);
  return errors;
}

FieldErrors CylinderObstacle::Validate() const {
  FieldErrors errors;
  RequireFinite("center_xy_m/0", center_xy_m.x(), &errors);
  RequireFinite("center_xy_m/1", center_xy_m.y(), &errors);
  RequirePositive("radius_m", radius_m, &errors);
  RequirePositive("height_m", height_m, &errors);
  RequireIntInRange("sides", sides, 6, 256, &errors);
  return errors;
}

FieldErrors RandomObstacles::Validate() const {
  FieldErrors errors;
  RequireInRange("per_100m", per_100m, 0.0, 1000.0, &errors);
  RequireInterval("along_range_m", along_range_m, &errors);
  RequireInterval("across_range_m", across_range_m, &errors);
  for (int axis = 0; axis < 3; ++axis) {
    const std::string index = std::to_string(axis);
    if (kind == ObstacleKind::kCylinder && axis == 1) continue;
    RequirePositive("size_min_m/" + index, size_min_m[axis], &errors);
    if (!(std::isfinite(size_max_m[axis]) && size_max_m[axis] >= size_min_m[axis])) {
      errors.push_back({"size_max_m/" + index, "expected a number >= size_min_m/" + index + " (" +
                                                   FormatValue(size_min_m[axis]) + "), found " +
                                                   FormatValue(size_max_m[axis])});
    }
  }
  RequireInRange("max_yaw_deg", max_yaw_deg, 0.0, 180.0, &errors);
  RequireNonNegative("min_gap_m", min_gap_m, &errors);
  return errors;
}

FieldErrors NoiseLayer::Validate() const {
  FieldErrors errors;
  RequireInRange("amplitude_m", amplitude_m, -1000.0, 1000.0, &errors);
  RequireInRange("base_wavelength_m", base_wavelength_m, 0.01, 1.0e5, &errors);
  RequireIntInRange("octaves", octaves, 1, limits::kMaxNoiseOctaves, &errors);
  if (!(std::isfinite(persistence) && persistence > 0.0 && persistence <= 1.0)) {
    errors.push_back({"persistence", "expected a number in (0, 1], found " + FormatValue(persistence)});
  }
  RequireInRange("lacunarity", lacunarity, 1.0, 4.0, &errors);
  return errors;
}

FieldErrors SinusoidLayer::Validate() const {
  FieldErrors errors;
  RequireInRange("amplitude_m", amplitude_m, -1000.0, 1000.0, &errors);
  RequireInRange("wavelength_m", wavelength_m, 0.01, 1.0e6, &errors);
  RequireFinite("direction_deg", direction_deg, &errors);
  RequireFinite("phase_deg", phase_deg, &errors);
  return errors;
}

FieldErrors SlopeLayer::Validate() const {
  FieldErrors errors;
  RequireInRange("grade", grade, -10.0, 10.0, &errors);
  RequireFinite("direction_deg", direction_deg, &errors);
  RequireFinite("origin_xy_m/0", origin_xy_m.x(), &errors);
  RequireFinite("origin_xy_m/1", origin_xy_m.y(), &errors);
  RequireInterval("extent_m", extent_m, &errors);
  return errors;
}

FieldErrors StepLayer::Validate() const {
  FieldErrors errors;
  RequireFinite("position_m", position_m, &errors);
  RequireInRange("rise_m", rise_m, -1000.0, 1000.0, &errors);
  RequireNonNegative("transition_m", transition_m, &errors);
  RequireFinite("direction_deg", direction_deg, &errors);
  return errors;
}

FieldErrors DitchLayer::Validate() const {
  FieldErrors errors;
  RequireFinite("center_xy_m/0", center_xy_m.x(), &errors);
  RequireFinite("center_xy_m/1", center_xy_m.y(), &errors);
  RequireFinite("direction_deg", direction_deg, &errors);
  RequireInRange("depth_m", depth_m, 1e-6, 1000.0, &errors);
  RequireNonNegative("bottom_width_m", bottom_width_m, &errors);
  RequireNonNegative("wall_width_m", wall_width_m, &errors);
  return errors;
}

bool TerrainSpec::IsFlat() const {
  return fbm.empty() && ridged.empty() && sinusoids.empty() && slopes.empty() && steps.empty() && ditches.empty() &&
         dem_file.empty() && octomap_file.empty();
}

FieldErrors TerrainSpec::Validate() const {
  FieldErrors errors;
  RequireInRange("resolution_m", resolution_m, 0.01, 10.0, &errors);
  const std::size_t layers =
      fbm.size() + ridged.size() + sinusoids.size() + slopes.size() + steps.size() + ditches.size();
  if (layers > static_cast<std::size_t>(limits::kMaxTerrainLayers)) {
    std::pair<std::size_t, const char*> longest{fbm.size(), "fbm"};
    for (const auto& list :
         {std::pair{ridged.size(), "ridged"}, std::pair{sinusoids.size(), "sinusoids"},
          std::pair{slopes.size(), "slopes"}, std::pair{steps.size(), "steps"}, std::pair{ditches.size(), "ditches"}}) {
      if (list.first > longest.first) longest = list;
    }
    RequireWithinLimit(longest.second,
                       "fbm + ridged + sinusoids + slopes + steps + ditches give layers:", static_cast<double>(layers),
                       limits::kMaxTerrainLayers, "kMaxTerrainLayers", &errors);
    return errors;  // do not validate (or build) an unbounded list
  }
  ValidateEach("fbm", fbm, &errors);
  ValidateEach("ridged", ridged, &errors);
  ValidateEach("sinusoids", sinusoids, &errors);
  ValidateEach("slopes", slopes, &errors);
  ValidateEach("steps", steps, &errors);
  ValidateEach("ditches", ditches, &errors);
  if (!(std::isfinite(dem_vertical_scale) && dem_vertical_scale != 0.0)) {
    errors.push_back(
        {"dem_vertical_scale", "expected a finite non-zero number, found " + FormatValue(dem_vertical_scale)});
  }
  RequireFinite("dem_vertical_offset_m", dem_vertical_offset_m, &errors);
  RequireFinite("dem_origin_xy/0", dem_origin_xy.x(), &errors);
  RequireFinite("dem_origin_xy/1", dem_origin_xy.y(), &errors);
  if (!dem_origin_lat_lon_deg.empty()) {
    if (dem_origin_lat_lon_deg.size() != 2) {
      errors.push_back({"dem_origin_lat_lon_deg", "expected [latitude, longitude] in degrees, found " +
                                                      std::to_string(dem_origin_lat_lon_deg.size()) + " numbers"});
    } else {
      RequireInRange("dem_origin_lat_lon_deg/0", dem_origin_lat_lon_deg[0], -89.999, 89.999, &errors);
      RequireInRange("dem_origin_lat_lon_deg/1", dem_origin_lat_lon_deg[1], -180.0, 180.0, &errors);
    }
    if (dem_origin_xy != Eigen::Vector2d::Zero()) {
      errors.push_back({"dem_origin_lat_lon_deg",
                        "give the corridor origin once: dem_origin_xy or dem_origin_lat_lon_deg, not both"});
    }
  }
  RequireInRange("dem_rotation_deg", dem_rotation_deg, -360.0, 360.0, &errors);
  RequireInRange("octomap_fill_radius_m", octomap_fill_radius_m, 0.0, 100.0, &errors);
  RequireInRange("octomap_max_hole_fraction", octomap_max_hole_fraction, 0.0, 1.0, &errors);
  return errors;
}

FieldErrors WorldSpec::Validate() const {
  FieldErrors errors;
  RequireFinite("ground_height_m", ground_height_m, &errors);
  RequireInRange("octomap_resolution_m", octomap_resolution_m, 0.005, 1.0, &errors);
  for (const auto& [name, range] : {std::pair{"x_range_m", x_range_m}, std::pair{"y_range_m", y_range_m}}) {
    if (!(range.allFinite() && range[1] > range[0])) {
      errors.push_back({name, "expected [min, max] with max > min, found [" + FormatValue(range[0]) + ", " +
                                  FormatValue(range[1]) + "]"});
    }
  }
  if (!(std::isfinite(ceiling_m) && ceiling_m > ground_height_m)) {
    errors.push_back({"ceiling_m", "expected a number above ground_height_m (" + FormatValue(ground_height_m) +
                                       "), found " + FormatValue(ceiling_m)});
  }
  AppendNested("terrain", terrain.Validate(), &errors);
  if (errors.empty()) {
    RequireWithinLimit("x_range_m",
                       "[" + FormatValue(x_range_m[0]) + ", " + FormatValue(x_range_m[1]) + "] gives an extent [m]:",
                       x_range_m[1] - x_range_m[0], limits::kMaxWorldExtentM, "kMaxWorldExtentM", &errors);
    RequireWithinLimit("y_range_m",
                       "[" + FormatValue(y_range_m[0]) + ", " + FormatValue(y_range_m[1]) + "] gives an extent [m]:",
                       y_range_m[1] - y_range_m[0], limits::kMaxWorldExtentM, "kMaxWorldExtentM", &errors);
    if (build == WorldBuild::kExtent) {
      const FieldErrors limit = BuildLimitErrors(*this, Extent(), true);
      errors.insert(errors.end(), limit.begin(), limit.end());
    } else {
      for (const auto& [name, value] : {std::pair{"x_range_m", x_range_m.cwiseAbs().maxCoeff()},
                                        std::pair{"y_range_m", y_range_m.cwiseAbs().maxCoeff()}}) {
        if (value > limits::kMaxWorldExtentM) {
          errors.push_back({name, "expected |value| <= " + FormatValue(limits::kMaxWorldExtentM) +
                                      " m (kMaxWorldExtentM) from the world origin, found " + FormatValue(value)});
        }
      }
    }
  }
  if (!(std::isfinite(reach_m) && reach_m > 0.0 && reach_m <= limits::kMaxWorldExtentM)) {
    errors.push_back({"reach_m", "expected a distance in (0, " + FormatValue(limits::kMaxWorldExtentM) + "] m, found " +
                                     FormatValue(reach_m)});
  }
  RequireNonNegative("start_pad_radius_m", start_pad_radius_m, &errors);
  RequireFinite("start_pad_xy_m/0", start_pad_xy_m.x(), &errors);
  RequireFinite("start_pad_xy_m/1", start_pad_xy_m.y(), &errors);
  const std::size_t listed = boxes.size() + walls.size() + cylinders.size();
  if (listed > static_cast<std::size_t>(limits::kMaxListedObstacles)) {
    RequireWithinLimit("boxes", "boxes + walls + cylinders give obstacles:", static_cast<double>(listed),
                       limits::kMaxListedObstacles, "kMaxListedObstacles", &errors);
    return errors;  // do not validate an unbounded list
  }
  if (random_obstacles.size() > static_cast<std::size_t>(limits::kMaxRandomObstacleSets)) {
    RequireWithinLimit("random_obstacles", "gives sets:", static_cast<double>(random_obstacles.size()),
                       limits::kMaxRandomObstacleSets, "kMaxRandomObstacleSets", &errors);
    return errors;
  }
  ValidateEach("boxes", boxes, &errors);
  ValidateEach("walls", walls, &errors);
  ValidateEach("cylinders", cylinders, &errors);
  ValidateEach("random_obstacles", random_obstacles, &errors);
  if (surfaces.size() > static_cast<std::size_t>(kMaxSurfaceRegions)) {
    RequireWithinLimit("surfaces", "gives regions:", static_cast<double>(surfaces.size()), kMaxSurfaceRegions,
                       "kMaxSurfaceRegions", &errors);
  } else {
    ValidateEach("surfaces", surfaces, &errors);
  }
  double expected_random = 0.0;
  for (const RandomObstacles& set : random_obstacles) {
    const bool whole = set.along_range_m[0] == 0.0 && set.along_range_m[1] == 0.0;
    const double along = whole ? x_range_m[1] - x_range_m[0] : set.along_range_m[1] - set.along_range_m[0];
    if (std::isfinite(along) && std::isfinite(set.per_100m)) expected_random += set.per_100m * std::abs(along) / 100.0;
  }
  RequireWithinLimit("random_obstacles", "per_100m over the along ranges gives expected obstacles:", expected_random,
                     limits::kMaxRandomObstacles, "kMaxRandomObstacles", &errors);
  return errors;
}

FieldErrors BuildLimitErrors(const WorldSpec& spec, const BuildRegion& region, bool octree) {
  FieldErrors errors;
  const Eigen::Vector2d size = region.high_m - region.low_m;
  const bool whole = region.low_m == spec.Extent().low_m && region.high_m == spec.Extent().high_m;
  const std::string over =
      whole ? "over the corridor"
            : "over the region the mission reaches (" + FormatValue(size.x()) + " m x " + FormatValue(size.y()) + " m)";
  const double resolution = spec.octomap_resolution_m;
  if (octree) {
    RequireWithinLimit("octomap_resolution_m",
                       FormatValue(resolution) + " " + over + " gives voxel columns (coarsen the map or shrink the " +
                           (whole ? "extent" : "mission or reach_m") + "):",
                       size.x() * size.y() / (resolution * resolution), WorldSpec::kMaxVoxelColumns, "kMaxVoxelColumns",
                       &errors);
  }
  const double h = spec.terrain.resolution_m;
  RequireWithinLimit(
      "terrain/resolution_m", FormatValue(h) + " " + over + " gives heightfield nodes (coarsen or shrink):",
      (size.x() / h + 2.0) * (size.y() / h + 2.0), WorldSpec::kMaxTerrainNodes, "kMaxTerrainNodes", &errors);
  if (!octree) return errors;
  const FieldErrors keys = OctreeKeyRangeErrors(spec, region);
  errors.insert(errors.end(), keys.begin(), keys.end());
  return errors;
}

FieldErrors OctreeKeyRangeErrors(const WorldSpec& spec, const BuildRegion& region) {
  FieldErrors errors;
  const double reach = WorldSpec::kMaxVoxelsFromOrigin * spec.octomap_resolution_m;
  const double x_extreme = std::max(std::abs(region.low_m.x()), std::abs(region.high_m.x()));
  const double y_extreme = std::max(std::abs(region.low_m.y()), std::abs(region.high_m.y()));
  for (const auto& [name, value] : {std::pair{"x_range_m", x_extreme}, std::pair{"y_range_m", y_extreme},
                                    std::pair{"ceiling_m", std::abs(spec.ceiling_m)},
                                    std::pair{"ground_height_m", std::abs(spec.ground_height_m)}}) {
    if (value > reach) {
      errors.push_back({name, "expected |value| <= " + FormatValue(reach) +
                                  " m (the OctoMap's key range at this resolution), found " + FormatValue(value)});
    }
  }
  return errors;
}

}  // namespace ridgeline::world
