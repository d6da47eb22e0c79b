#pragma once
/// @file
/// Real terrain: a DEM raster read through GDAL and resampled onto the world grid.

#include "world/world_geometry.h"

#include <cstddef>

namespace ridgeline::world {

/// Most raster cells read under one corridor (128 MiB of doubles): a finer
/// DEM is refused with a request to resample it.
inline constexpr std::size_t kMaxDemWindowCells = 16'000'000;

/// Adds terrain.dem_file, resampled bilinearly at every node of `grid`, to
/// the grid's heights. A node at world (x, y) samples the DEM at
/// terrain.dem_origin_xy + (x, y) in the raster's georeferenced coordinates
/// (world metres converted to the CRS's linear unit; a geographic CRS is
/// refused). DEM value d (band unit feet converted to metres)
/// becomes d * dem_vertical_scale + dem_vertical_offset_m, then the minimum
/// over the grid is subtracted when dem_subtract_minimum.
/// @throws std::runtime_error naming the file when it is missing, not a
/// raster GDAL can read, has no band, a degenerate geotransform, does not
/// cover the corridor, has no-data or non-finite heights under it, or needs
/// more than kMaxDemWindowCells cells read.
void AddDemLayer(const TerrainSpec& terrain, HeightGrid* grid);

}  // namespace ridgeline::world
