#pragma once
/// @file
/// Writing a world to files: previews, heightmap, mesh, OctoMap and a JSON record.

#include <string>

#include "world/occupancy_map.h"
#include "world/world_geometry.h"

namespace ridgeline::world {

/// Surface heights (terrain and obstacle tops) sampled at the heightfield's
/// nodes, row-major with x fastest; the first row is y = y_min.
std::vector<double> SampleSurface(const WorldGeometry& world);

/// An 8-bit RGB PNG, one pixel per heightfield node, north (+y) up:
/// hypsometric colour (low green to high brown) times a Lambertian hillshade
/// lit from the north-west at 45 degrees elevation.
/// @throws std::runtime_error when the file cannot be written.
void WriteShadedReliefPng(const WorldGeometry& world, const std::string& path);

/// A 16-bit grayscale PNG of the surface heights, north up; value v maps to
/// z = min + v (max - min) / 65535 (min, max as returned).
/// @throws std::runtime_error when the file cannot be written.
void WriteHeightmapPng(const WorldGeometry& world, const std::string& path, double* min_height_m, double* max_height_m);

/// A binary little-endian PLY mesh: the heightfield's triangles (Bullet's
/// split) and every obstacle prism, world ENU metres.
/// @throws std::runtime_error when the file cannot be written.
void WriteMeshPly(const WorldGeometry& world, const std::string& path);

/// The map's OcTree as an OctoMap binary file (.bt, viewable in octovis).
/// @throws std::runtime_error when the file cannot be written.
void WriteOctomapBt(const OccupancyMap& map, const std::string& path);

}  // namespace ridgeline::world
