// libFuzzer harness: a heightmap image (PNG, 8- or 16-bit grey, as
// `ridgeline world` writes heightmap.png) placed by a fixed world file
// (heightmap.pgw: 0.5 m pixels, upper-left pixel centre at (-1, 3)) ->
// AddDemLayer onto a 9 x 9 grid of 0.25 m at the world origin. GDAL's PNG
// driver (libpng; neither instrumented) decodes; the harness checks our loader.
// Contract checked: refusal only by std::runtime_error naming the file;
// accepted heights are finite; no crash, hang or UB.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/gdal_fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ridgeline::fuzz::KeepOnlyGdalDrivers({"PNG"});
  std::ofstream(ridgeline::fuzz::ScratchDirectory() / "heightmap.pgw") << "0.5\n0\n0\n-0.5\n-1\n3\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridgeline;
  static const std::string path = (fuzz::ScratchDirectory() / "heightmap.png").string();
  fuzz::WriteBytes(path, data, size);
  world::TerrainSpec terrain;
  terrain.dem_file = path;
  terrain.dem_vertical_scale = 0.01;
  world::HeightGrid grid(Eigen::Vector2d::Zero(), 0.25, 9, 9, 0.0);
  try {
    world::AddDemLayer(terrain, &grid);
  } catch (const std::runtime_error& error) {
    fuzz::Check(std::string(error.what()).find(path) != std::string::npos);
    return 0;
  }
  for (const double height : grid.heights()) fuzz::Check(std::isfinite(height));
  return 0;
}
