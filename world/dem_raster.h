#pragma once
/// @file
/// Real terrain: a DEM raster read through GDAL and resampled onto the world grid.

#include "world/world_geometry.h"

#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace ridgeline::world {

/// Most raster cells read under one corridor (128 MiB of doubles): a finer
/// DEM is refused with a request to resample it.
inline constexpr std::size_t kMaxDemWindowCells = 16'000'000;

/// Largest geographic DEM layer kept for the next build of the same
/// corridor: 256 MiB of heights (33.5 M nodes).
inline constexpr std::size_t kMaxKeptDemLayerBytes = std::size_t{256} << 20;

/// Largest error of the geographic warp's approximated transformation, in
/// raster cells (the sum of the column and row errors at the midpoint of
/// each interpolated run of nodes; GDAL's approximate transformer): 3 um
/// on a 1 arc-second cell. A node's height then differs from that of its
/// exact transformation by about this times the largest height difference
/// between neighbouring cells under it (bilinear sampling changes by at
/// most that per cell moved).
inline constexpr double kDemWarpMaxErrorCells = 1e-7;

/// How AddDemLayer placed the DEM on the world grid.
struct DemSampling {
  bool reprojected = false;  ///< True for a geographic raster, warped to local_crs.
  std::string local_crs;     ///< PROJ string of the local transverse Mercator (reprojected only).
  Eigen::Vector2d origin_in_raster_crs =
      Eigen::Vector2d::Zero();  ///< World x/y = 0 in the raster's CRS units (x: easting or longitude).
};

/// Adds terrain.dem_file, resampled bilinearly at every node of `grid`, to
/// the grid's heights. World x/y = 0 is the corridor origin: terrain.dem_origin_xy
/// in the raster's own coordinates, or terrain.dem_origin_lat_lon_deg (WGS 84)
/// transformed into them.
///
/// Projected raster: node (x, y) samples the raster at origin + (x, y)
/// (metres converted to the CRS's linear unit). Geographic raster: the raster
/// is warped (GDALReprojectImage, bilinear, each node's transformation
/// within kDemWarpMaxErrorCells of the exact one) onto the world grid in
/// the transverse Mercator with scale 1 on the meridian of the origin and
/// the origin at (0, 0) on the raster's own datum, so world x is east and
/// y north at the origin.
/// DEM value d (band unit feet converted to metres) becomes
/// d * dem_vertical_scale + dem_vertical_offset_m, then the minimum over the
/// grid is subtracted when dem_subtract_minimum.
///
/// The geographic layer last sampled in the process (up to
/// kMaxKeptDemLayerBytes; its warp costs several times a projected layer's
/// sampling) is kept: a later call with the same files (the dataset's files, sidecars and
/// a VRT's sources, each the same device, inode, size and modification
/// time), the same DEM fields of `terrain` and a grid of the same nodes adds
/// the kept heights, the same values, without warping the raster again
/// (the check of a campaign's world files, then its flights). A layer read
/// from a file modified less than 2 s before is not kept (modified again
/// within the file system's timestamp granularity, the file could keep its
/// size and modification time). A projected layer is sampled every time:
/// that costs about what keeping it saves.
/// @throws std::runtime_error naming the file (with GDAL's own messages)
/// when it is missing, not a raster GDAL can read, has no band, a degenerate
/// geotransform, does not cover the corridor, has no-data or non-finite
/// heights under it, needs more than kMaxDemWindowCells cells read, or
/// cannot be reprojected.
DemSampling AddDemLayer(const TerrainSpec& terrain, HeightGrid* grid);

/// DEM layers of this process so far: sampled from their rasters, and added
/// from the kept geographic layer.
struct DemLayerCounts {
  std::size_t sampled = 0;  ///< Read and resampled.
  std::size_t reused = 0;   ///< Added from the kept layer.
};

/// The counts of AddDemLayer's layers in this process.
DemLayerCounts CountDemLayers();

}  // namespace ridgeline::world
