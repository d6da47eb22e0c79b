#pragma once
// GDAL set-up shared by the raster harnesses (dem_fuzzer, heightmap_fuzzer).
#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "world/dem_raster.h"
#include "world/world_geometry.h"

namespace ridgeline::fuzz {

/// Registers GDAL the way AddDemLayer does (its once-only GDALAllRegister, by
/// one call on a missing file), then deregisters every driver not in `keep`, so
/// that executions go to the formats under test rather than to GDAL probing
/// ~200 drivers. Silences GDAL's error printing and sidecar (.aux.xml) writing.
inline void KeepOnlyGdalDrivers(const std::set<std::string>& keep) {
  CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
  CPLSetErrorHandler(CPLQuietErrorHandler);
  world::TerrainSpec terrain;
  terrain.dem_file = "/nonexistent/ridgeline_fuzz.asc";
  world::HeightGrid grid(Eigen::Vector2d::Zero(), 1.0, 2, 2, 0.0);
  try {
    world::AddDemLayer(terrain, &grid);
  } catch (const std::runtime_error&) {
  }
  // Deregistered drivers stay reachable here (GDAL no longer owns them); never
  // destroyed, so that LeakSanitizer's check at exit still sees them.
  static auto* const deregistered = new std::vector<GDALDriverH>();
  for (int i = GDALGetDriverCount() - 1; i >= 0; --i) {
    GDALDriverH driver = GDALGetDriver(i);
    if (keep.count(GDALGetDriverShortName(driver)) == 0) {
      GDALDeregisterDriver(driver);
      deregistered->push_back(driver);
    }
  }
}

}  // namespace ridgeline::fuzz
