#pragma once
/// @file
/// The fixed description of a world: terrain layers, obstacles, extent, map resolution.
///
/// Frame: world ENU, metres. x east (the default along-track direction),
/// y north, z up. The terrain is ground_height_m plus the sum of the terrain
/// layers, sampled on a grid over the corridor (flat ground when there are
/// no layers). Obstacles stand on the terrain.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/field_error.h"
#include "core/spec_limits.h"
#include "world/surface_region.h"

namespace ridgeline::world {

/// An axis-aligned box resting on the ground (the paper's carton is one).
struct BoxObstacle {
  Eigen::Vector2d center_xy_m{0.0, 0.0};  ///< Centre of the footprint, world x/y [m].
  Eigen::Vector3d size_m{1.2, 0.8,
                         0.48};  ///< Edge lengths along x, y, z [m] (z above the footprint's lowest terrain point).
  double yaw_deg = 0.0;          ///< Rotation of the footprint about world z, from +x toward +y [deg].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("center_xy_m", center_xy_m);
    visitor.Required("size_m", size_m);
    visitor.Optional("yaw_deg", yaw_deg);
  }
  FieldErrors Validate() const;
};

/// A thin wall: a box whose footprint runs from `start_xy_m` to `end_xy_m`.
struct WallObstacle {
  Eigen::Vector2d start_xy_m{0.0, -1.0};  ///< One end of the wall's centre line, world x/y [m].
  Eigen::Vector2d end_xy_m{0.0, 1.0};     ///< Other end of the centre line, world x/y [m].
  double thickness_m = 0.2;               ///< Wall thickness across the centre line [m].
  double height_m = 1.0;                  ///< Height above the footprint's lowest terrain point [m].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("start_xy_m", start_xy_m);
    visitor.Required("end_xy_m", end_xy_m);
    visitor.Optional("thickness_m", thickness_m);
    visitor.Required("height_m", height_m);
  }
  FieldErrors Validate() const;
};

/// A vertical cylinder (pole, tree trunk), modelled exactly as a regular
/// prism of `sides` faces inscribed in the circle of `radius_m`. The prism
/// is the geometry for every query (Bullet and the rangefinder alike); it
/// lies inside the true cylinder by at most radius_m (1 - cos(pi / sides)).
struct CylinderObstacle {
  Eigen::Vector2d center_xy_m{0.0, 0.0};  ///< Axis position, world x/y [m].
  double radius_m = 0.15;                 ///< Circumscribed radius [m].
  double height_m = 2.0;                  ///< Height above the footprint's lowest terrain point [m].
  int sides = 32;                         ///< Number of prism faces [-], 6..256.

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("center_xy_m", center_xy_m);
    visitor.Required("radius_m", radius_m);
    visitor.Required("height_m", height_m);
    visitor.Optional("sides", sides);
  }
  FieldErrors Validate() const;
};

/// Shape of an obstacle.
enum class ObstacleKind {
  kBox,       ///< "box": a rectangular footprint.
  kCylinder,  ///< "cylinder": a circular footprint (a polygon of many sides).
  kWall,      ///< "wall": a thin rectangular footprint.
};

/// Spec names of ObstacleKind (core/enum_names.h).
constexpr std::array<std::pair<ObstacleKind, std::string_view>, 3> EnumNames(ObstacleKind /*unused*/) {
  return {{{ObstacleKind::kBox, "box"}, {ObstacleKind::kCylinder, "cylinder"}, {ObstacleKind::kWall, "wall"}}};
}

/// Randomly placed obstacles of one kind, drawn from the world's seed.
///
/// Count = round(per_100m * along extent / 100). Positions are uniform in
/// `along_range_m` x `across_range_m`; sizes uniform between the min and max
/// vectors. Candidates that overlap an earlier obstacle (by footprint circle
/// plus `min_gap_m`) or the start pad are redrawn, up to 100 tries each; the
/// number actually placed is in the world summary.
struct RandomObstacles {
  ObstacleKind kind = ObstacleKind::kBox;    ///< Shape (a wall spans across track).
  double per_100m = 10.0;                    ///< Density along the track [obstacles per 100 m].
  Eigen::Vector2d along_range_m{0.0, 0.0};   ///< World x interval used [m]; (0, 0) means the corridor.
  Eigen::Vector2d across_range_m{0.0, 0.0};  ///< World y interval used [m]; (0, 0) means the corridor.
  /// Minimum size: box (x, y, z) edges; cylinder (radius, -, height); wall (thickness, length, height) [m].
  Eigen::Vector3d size_min_m{0.3, 0.3, 0.2};
  Eigen::Vector3d size_max_m{1.2, 1.2, 0.8};  ///< Maximum size, same layout [m].
  double max_yaw_deg = 0.0;                   ///< Boxes and walls get a yaw uniform in +-max_yaw_deg [deg].
  double min_gap_m = 0.3;                     ///< Least horizontal gap between footprint circles [m].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("kind", kind);
    visitor.Required("per_100m", per_100m);
    visitor.Optional("along_range_m", along_range_m);
    visitor.Optional("across_range_m", across_range_m);
    visitor.Optional("size_min_m", size_min_m);
    visitor.Optional("size_max_m", size_max_m);
    visitor.Optional("max_yaw_deg", max_yaw_deg);
    visitor.Optional("min_gap_m", min_gap_m);
  }
  FieldErrors Validate() const;
};

/// Fractal (fBm) or ridged gradient noise:
///   fbm:    h = amplitude_m * sum_o persistence^o * n(lacunarity^o * p / base_wavelength_m)
///   ridged: h = amplitude_m * sum_o persistence^o * (1 - |n(...)|)^2
/// with n a 2-D gradient (Perlin) noise in about [-1, 1], one seed per octave.
struct NoiseLayer {
  double amplitude_m = 0.5;         ///< Height scale of the first octave [m].
  double base_wavelength_m = 10.0;  ///< Feature size of the first octave [m].
  int octaves = 4;                  ///< Number of octaves [-], 1..16.
  double persistence = 0.5;         ///< Amplitude ratio between octaves [-], (0, 1].
  double lacunarity = 2.0;          ///< Frequency ratio between octaves [-], [1, 4].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("amplitude_m", amplitude_m);
    visitor.Required("base_wavelength_m", base_wavelength_m);
    visitor.Optional("octaves", octaves);
    visitor.Optional("persistence", persistence);
    visitor.Optional("lacunarity", lacunarity);
  }
  FieldErrors Validate() const;
};

/// h = amplitude_m sin(2 pi s / wavelength_m + phase), s = p . (cos a, sin a).
struct SinusoidLayer {
  double amplitude_m = 0.2;    ///< Peak height [m].
  double wavelength_m = 5.0;   ///< Wavelength along the direction [m].
  double direction_deg = 0.0;  ///< Direction a of propagation from +x toward +y [deg].
  double phase_deg = 0.0;      ///< Phase at the origin [deg].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("amplitude_m", amplitude_m);
    visitor.Required("wavelength_m", wavelength_m);
    visitor.Optional("direction_deg", direction_deg);
    visitor.Optional("phase_deg", phase_deg);
  }
  FieldErrors Validate() const;
};

/// Planar slope or ramp along direction a: with s = (p - origin) . (cos a, sin a),
/// h = grade * clamp(s, start_m, end_m) (start/end +-infinity when absent: a plane).
struct SlopeLayer {
  double grade = 0.1;                     ///< Rise over run [-].
  double direction_deg = 0.0;             ///< Uphill direction from +x toward +y [deg].
  Eigen::Vector2d origin_xy_m{0.0, 0.0};  ///< Where s = 0, world x/y [m].
  Eigen::Vector2d extent_m{-1e9, 1e9};    ///< [start, end] of the rising part along s [m]; flat outside.

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("grade", grade);
    visitor.Optional("direction_deg", direction_deg);
    visitor.Optional("origin_xy_m", origin_xy_m);
    visitor.Optional("extent_m", extent_m);
  }
  FieldErrors Validate() const;
};

/// A step or cliff across the track: h = rise_m * ramp((s - position_m) / transition_m),
/// ramp going 0 -> 1 over [-1/2, 1/2]; transition 0 is a cliff as sharp as the grid.
struct StepLayer {
  double position_m = 10.0;    ///< Step centre along s = p . (cos a, sin a) [m].
  double rise_m = 0.3;         ///< Height change across the step (negative: a drop) [m].
  double transition_m = 0.0;   ///< Width of the transition [m], >= 0.
  double direction_deg = 0.0;  ///< Direction a in which the step is crossed [deg].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("position_m", position_m);
    visitor.Required("rise_m", rise_m);
    visitor.Optional("transition_m", transition_m);
    visitor.Optional("direction_deg", direction_deg);
  }
  FieldErrors Validate() const;
};

/// A ditch or trench: a flat bottom of width bottom_width_m, depth_m below
/// the surrounding terrain, with straight walls each wall_width_m wide, centred
/// on the line through center_xy_m along direction a.
struct DitchLayer {
  Eigen::Vector2d center_xy_m{10.0, 0.0};  ///< A point on the centre line, world x/y [m].
  double direction_deg = 90.0;             ///< Direction of the centre line [deg] (90: across an x track).
  double depth_m = 0.3;                    ///< Depth of the bottom [m], > 0.
  double bottom_width_m = 0.5;             ///< Width of the flat bottom [m], >= 0.
  double wall_width_m = 0.1;               ///< Horizontal width of each wall [m], >= 0.

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("center_xy_m", center_xy_m);
    visitor.Optional("direction_deg", direction_deg);
    visitor.Required("depth_m", depth_m);
    visitor.Optional("bottom_width_m", bottom_width_m);
    visitor.Optional("wall_width_m", wall_width_m);
  }
  FieldErrors Validate() const;
};

/// Terrain: layers that add to ground_height_m, sampled on a square grid.
struct TerrainSpec {
  double resolution_m = 0.1;       ///< Heightfield grid spacing [m], [0.01, 10].
  std::vector<NoiseLayer> fbm;     ///< Fractal gradient-noise layers.
  std::vector<NoiseLayer> ridged;  ///< Ridged gradient-noise layers.
  std::vector<SinusoidLayer> sinusoids;
  std::vector<SlopeLayer> slopes;      ///< Planar slopes and ramps.
  std::vector<StepLayer> steps;        ///< Steps and cliffs.
  std::vector<DitchLayer> ditches;     ///< Ditches and trenches.
  std::string dem_file;                ///< A DEM raster (GDAL) added as a layer; empty: none.
  double dem_vertical_scale = 1.0;     ///< Multiplies DEM values into metres (e.g. 0.3048 for feet) [-].
  double dem_vertical_offset_m = 0.0;  ///< Added after scaling: datum shift to the world's z = 0 [m].
  bool dem_subtract_minimum = true;    ///< Shift the cropped DEM so its lowest point is at 0 [-].
  Eigen::Vector2d dem_origin_xy = {
      0.0, 0.0};  ///< DEM coordinate placed at world x/y = 0 (DEM CRS units; longitude, latitude for a geographic DEM).
  std::vector<double>
      dem_origin_lat_lon_deg;  ///< WGS 84 latitude, longitude placed at world x/y = 0 [deg]; empty: dem_origin_xy.
  double dem_rotation_deg =
      0.0;                   ///< World +x from the DEM's x axis (east) toward its y axis (north) [deg], [-360, 360].
  std::string octomap_file;  ///< A scanned OctoMap (.bt) whose top surface is added as a layer; empty: none.
  double octomap_fill_radius_m =
      1.0;  ///< A node under no occupied voxel takes the nearest covered node's height within this distance [m].
  double octomap_max_hole_fraction =
      0.05;  ///< Most heightfield nodes under no occupied voxel, as a fraction of all [-], [0, 1].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("resolution_m", resolution_m);
    visitor.Optional("fbm", fbm);
    visitor.Optional("ridged", ridged);
    visitor.Optional("sinusoids", sinusoids);
    visitor.Optional("slopes", slopes);
    visitor.Optional("steps", steps);
    visitor.Optional("ditches", ditches);
    visitor.Optional("dem_file", dem_file);
    visitor.Optional("dem_vertical_scale", dem_vertical_scale);
    visitor.Optional("dem_vertical_offset_m", dem_vertical_offset_m);
    visitor.Optional("dem_subtract_minimum", dem_subtract_minimum);
    visitor.Optional("dem_origin_xy", dem_origin_xy);
    visitor.Optional("dem_origin_lat_lon_deg", dem_origin_lat_lon_deg);
    visitor.OptionalOmittedAtDefault("dem_rotation_deg", dem_rotation_deg, 0.0);
    visitor.Optional("octomap_file", octomap_file);
    visitor.Optional("octomap_fill_radius_m", octomap_fill_radius_m);
    visitor.Optional("octomap_max_hole_fraction", octomap_max_hole_fraction);
  }
  /// True when no layer changes the ground (the world is the flat plane).
  bool IsFlat() const;
  FieldErrors Validate() const;
};

/// How much of a world's extent is built for a flight.
enum class WorldBuild {
  kExtent,        ///< "extent": all of x_range_m x y_range_m.
  kMissionReach,  ///< "mission_reach": the part of the extent the flight's mission can reach (sim/world_extent.h).
};

/// Spec names of WorldBuild (core/enum_names.h).
constexpr std::array<std::pair<WorldBuild, std::string_view>, 2> EnumNames(WorldBuild /*unused*/) {
  return {{{WorldBuild::kExtent, "extent"}, {WorldBuild::kMissionReach, "mission_reach"}}};
}

/// The x/y rectangle of a world that is built: its heightfield's nodes, the
/// rangefinder's voxel columns and Bullet's terrain cover it and nothing else.
struct BuildRegion {
  Eigen::Vector2d low_m = Eigen::Vector2d::Zero();   ///< Lower corner, world x/y [m].
  Eigen::Vector2d high_m = Eigen::Vector2d::Zero();  ///< Upper corner, world x/y [m].
};

/// A world: terrain plus obstacles inside a bounded corridor.
///
/// Seed: the world's random layers and placements draw from
/// RandomStream(StreamKey(seed, 0, "world")), or, with seed_per_flight, from
/// StreamKey(campaign seed, flight index, "world") so that every flight of a
/// campaign gets its own terrain (see WorldKey in world_geometry.h).
struct WorldSpec {
  double ground_height_m = 0.0;                   ///< Base height of the terrain, world z [m].
  std::vector<BoxObstacle> boxes;                 ///< Obstacles standing on the ground.
  Eigen::Vector2d x_range_m{-5.0, 25.0};          ///< Corridor extent along world x [m] (min, max).
  Eigen::Vector2d y_range_m{-5.0, 5.0};           ///< Corridor extent along world y [m] (min, max).
  double ceiling_m = 20.0;                        ///< Top of the mapped volume, world z [m].
  double octomap_resolution_m = 0.05;             ///< Voxel edge of the rangefinder's OctoMap [m].
  std::uint64_t seed = 0;                         ///< World seed [-].
  bool seed_per_flight = false;                   ///< Derive the world seed from (campaign seed, flight index).
  TerrainSpec terrain;                            ///< Terrain layers (none: flat ground).
  std::vector<WallObstacle> walls;                ///< Walls standing on the terrain.
  std::vector<CylinderObstacle> cylinders;        ///< Poles and trunks standing on the terrain.
  std::vector<RandomObstacles> random_obstacles;  ///< Randomly placed obstacle sets.
  Eigen::Vector2d start_pad_xy_m{0.0, 0.0};       ///< Centre of the area kept clear of random obstacles [m].
  double start_pad_radius_m = 2.0;                ///< Radius of that area [m].
  std::vector<SurfaceRegion> surfaces;  ///< Water and canopy regions (world/surface_region.h); none: bare ground.
  /// What a flight builds: the whole extent, or only the rectangle its
  /// mission can reach (the planned track's bounding box grown by reach_m and
  /// the flyable margin, within the extent; sim/world_extent.h).
  WorldBuild build = WorldBuild::kExtent;
  /// With build "mission_reach": how far the vehicle's centre may stray from
  /// its planned track, across it and beyond its ends, before the flight ends
  /// as left_world [m], > 0.
  double reach_m = 5.0;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("ground_height_m", ground_height_m);
    visitor.Optional("boxes", boxes);
    visitor.Optional("x_range_m", x_range_m);
    visitor.Optional("y_range_m", y_range_m);
    visitor.Optional("ceiling_m", ceiling_m);
    visitor.Optional("octomap_resolution_m", octomap_resolution_m);
    visitor.Optional("seed", seed);
    visitor.Optional("seed_per_flight", seed_per_flight);
    visitor.Optional("terrain", terrain);
    visitor.Optional("walls", walls);
    visitor.Optional("cylinders", cylinders);
    visitor.Optional("random_obstacles", random_obstacles);
    visitor.Optional("start_pad_xy_m", start_pad_xy_m);
    visitor.Optional("start_pad_radius_m", start_pad_radius_m);
    visitor.OptionalOmittedAtDefault("surfaces", surfaces, std::vector<SurfaceRegion>{});
    visitor.OptionalOmittedAtDefault("build", build, WorldBuild::kExtent);
    visitor.OptionalOmittedAtDefault("reach_m", reach_m, 5.0);
  }
  /// Checks ranges; also refuses what core/spec_limits.h bounds (extent,
  /// layers, obstacle counts) and, with build "extent", what the whole extent
  /// would build (BuildLimitErrors). With build "mission_reach" the scenario
  /// applies BuildLimitErrors to the region its mission reaches.
  FieldErrors Validate() const;

  /// The whole extent as a region.
  BuildRegion Extent() const { return {{x_range_m[0], y_range_m[0]}, {x_range_m[1], y_range_m[1]}}; }

  /// Upper bound on (extent / resolution)^2 accepted, to bound memory and build time.
  static constexpr double kMaxVoxelColumns = limits::kMaxVoxelColumns;
  /// Upper bound on heightfield nodes: 1.6e7 nodes are 128 MiB of heights
  /// plus 64 MiB of per-cell bounds.
  static constexpr double kMaxTerrainNodes = limits::kMaxTerrainNodes;
  /// OctoMap keys reach +-32768 voxels from the origin; the corridor and
  /// ceiling must stay inside this many voxels.
  static constexpr double kMaxVoxelsFromOrigin = limits::kMaxVoxelsFromOrigin;
  /// Upper bound on surface regions (each is tested per rangefinder ray).
  static constexpr int kMaxSurfaceRegions = 64;
};

/// What building `region` of `spec` (valid but for these limits) would
/// exceed: heightfield nodes at terrain.resolution_m (kMaxTerrainNodes)
/// and, when `octree` (the region's OcTree is built: a whole-extent world,
/// whose spec promises map.bt, or an export), voxel columns at
/// octomap_resolution_m (kMaxVoxelColumns) and OctoMap's key range
/// (kMaxVoxelsFromOrigin voxels from the origin: the region, ceiling and
/// ground). Errors name the spec's own fields (octomap_resolution_m,
/// terrain/resolution_m, x_range_m, ...) and say what the region is.
FieldErrors BuildLimitErrors(const WorldSpec& spec, const BuildRegion& region, bool octree);

/// What of `region` of `spec`, its ceiling and its ground lies beyond
/// OctoMap's key range (kMaxVoxelsFromOrigin voxels of octomap_resolution_m
/// from the origin), so that no OcTree can hold it; part of BuildLimitErrors.
FieldErrors OctreeKeyRangeErrors(const WorldSpec& spec, const BuildRegion& region);

}  // namespace ridgeline::world
