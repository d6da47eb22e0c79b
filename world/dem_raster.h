#pragma once
/// @file
/// Real terrain: a DEM raster read through GDAL and resampled onto the world grid.

#include "world/world_geometry.h"

namespace ridgeline::world {

/// Adds terrain.dem_file, resampled bilinearly at every node of `grid`, to
/// the grid's heights. A node at world (x, y) samples the DEM at
/// terrain.dem_origin_xy + (x, y) in the raster's georeferenced coordinates
/// (world metres converted to the CRS's linear unit; a geographic CRS is
/// refused). DEM value d (band unit feet converted to metres)
/// becomes d * dem_vertical_scale + dem_vertical_offset_m, then the minimum
/// over the grid is subtracted when dem_subtract_minimum.
/// @throws std::runtime_error naming the file when it is missing, not a
/// raster GDAL can read, has no band, or does not cover the corridor.
void AddDemLayer(const TerrainSpec& terrain, HeightGrid* grid);

}  // namespace ridgeline::world
