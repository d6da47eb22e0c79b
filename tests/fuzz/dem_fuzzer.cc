// libFuzzer harness: a DEM raster file (GeoTIFF, ESRI ASCII grid, DTED, USGS
// DEM, XYZ: the formats docs/world.md names) -> AddDemLayer onto a 9 x 9 grid
// of 0.25 m at the world origin. GDAL (not instrumented) parses the bytes;
// the harness checks what our loader does with what GDAL hands back:
// georeferencing, units, sizes, no-data, coverage, resampling.
// Each input is read north-up and under a world frame turned by an angle
// its first byte picks. Contract checked: refusal only by std::runtime_error naming the file;
// accepted heights are finite; no crash, hang or UB.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/gdal_fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ridgeline::fuzz::KeepOnlyGdalDrivers({"GTiff", "AAIGrid", "DTED", "USGSDEM", "XYZ"});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridgeline;
  static const std::string path = (fuzz::ScratchDirectory() / "dem.asc").string();
  fuzz::WriteBytes(path, data, size);
  // North-up, then turned by an angle the bytes pick (terrain.dem_rotation_deg).
  for (const double rotation_deg : {0.0, size > 0 ? data[0] * (360.0 / 256.0) - 180.0 : 45.0}) {
    world::TerrainSpec terrain;
    terrain.dem_file = path;
    terrain.dem_rotation_deg = rotation_deg;
    world::HeightGrid grid(Eigen::Vector2d::Zero(), 0.25, 9, 9, 0.0);
    try {
      world::AddDemLayer(terrain, &grid);
    } catch (const std::runtime_error& error) {
      fuzz::Check(std::string(error.what()).find(path) != std::string::npos);
      continue;
    }
    for (const double height : grid.heights()) fuzz::Check(std::isfinite(height));
  }
  return 0;
}
