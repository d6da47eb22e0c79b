// A DEM in geographic coordinates (EPSG:4326) reprojected on load, checked
// against truths that do not go through AddDemLayer: published lengths of a
// degree on the WGS 84 ellipsoid, and the test's own transverse Mercator
// (a PROJ string written here) plus its own bilinear sampling of the raster.
#include <gdal.h>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/world/dem_test_raster.h"
#include "world/dem_raster.h"
#include "world/world_geometry.h"

namespace ridgeline::world {
namespace {

using testing::InverseLocalMercator;
using testing::TestRaster;

std::filesystem::path TempDir(const std::string& name) { return testing::DemTestDir("dem_geo_test", name); }

/// A raster in EPSG:4326 (or none) with its north-west corner at (west,
/// north) [deg], cells of (dlon, dlat) [deg].
TestRaster WriteGeoTiff(const std::filesystem::path& path, double west, double north, double dlon, double dlat,
                        int columns, int rows, const std::function<double(double, double)>& height,
                        bool with_crs = true) {
  return testing::WriteTestGeoTiff(path, with_crs ? 4326 : 0, west, north, dlon, dlat, columns, rows, height);
}

/// Metres per degree of latitude and of longitude at latitude phi on WGS 84
/// (the series of the standard geodesy tables, e.g. "Latitude" in the
/// Wikipedia / NGA tables: 111132.954 - 559.822 cos 2phi + 1.175 cos 4phi and
/// 111412.84 cos phi - 93.5 cos 3phi + 0.118 cos 5phi).
double MetresPerDegreeLatitude(double phi_deg) {
  const double phi = phi_deg * std::numbers::pi / 180.0;
  return 111132.954 - 559.822 * std::cos(2 * phi) + 1.175 * std::cos(4 * phi);
}
double MetresPerDegreeLongitude(double phi_deg) {
  const double phi = phi_deg * std::numbers::pi / 180.0;
  return 111412.84 * std::cos(phi) - 93.5 * std::cos(3 * phi) + 0.118 * std::cos(5 * phi);
}

/// The warp's stated error for `raster` [m]: twice kDemWarpMaxErrorCells
/// (the approximate transformer bounds the error at the midpoint of each
/// interpolated run) times the largest height difference between
/// neighbouring cells (bilinear sampling changes by at most that per cell
/// moved), plus the 1e-6 m to which an exactly transformed node matches.
double StatedWarpError(const TestRaster& raster) {
  const auto at = [&raster](int c, int r) {
    return raster
        .values[static_cast<std::size_t>(r) * static_cast<std::size_t>(raster.columns) + static_cast<std::size_t>(c)];
  };
  double largest_step = 0.0;
  for (int r = 0; r < raster.rows; ++r) {
    for (int c = 0; c < raster.columns; ++c) {
      if (c + 1 < raster.columns) largest_step = std::max(largest_step, std::abs(at(c + 1, r) - at(c, r)));
      if (r + 1 < raster.rows) largest_step = std::max(largest_step, std::abs(at(c, r + 1) - at(c, r)));
    }
  }
  return 2.0 * kDemWarpMaxErrorCells * largest_step + 1e-6;
}

/// Largest |node - the test's own bilinear sample at the node's inverse
/// projection| [m] over every `column_step`-th node of every `row_step`-th
/// row of `grid`, the local transverse Mercator at (lat0, lon0).
double LargestDifference(const HeightGrid& grid, const TestRaster& raster, double lat0, double lon0, int row_step = 1,
                         int column_step = 1) {
  const InverseLocalMercator inverse(lat0, lon0);
  double worst = 0.0;
  for (int j = 0; j < grid.ny(); j += row_step) {
    for (int i = 0; i < grid.nx(); i += column_step) {
      double lon = grid.origin_xy_m().x() + i * grid.resolution_m();
      double lat = grid.origin_xy_m().y() + j * grid.resolution_m();
      if (!inverse(lon, lat, &lon, &lat)) {
        ADD_FAILURE() << "the test's inverse projection failed at node " << i << ", " << j;
        return std::numeric_limits<double>::infinity();
      }
      worst = std::max(worst, std::abs(grid.Node(i, j) - raster.Sample(lon, lat)));
    }
  }
  return worst;
}

TEST(DemRasterGeographicTest, GivenAPlaneInLongitudeAndLatitudeThenHeightsFollowThePublishedDegreeLengths) {
  // Given h = 1000 (lon - 7) + 2000 (lat - 45) on 1e-4 degree cells (bilinear
  // is exact on it) and the corridor origin at 45 N, 7 E. When the world is
  // built, then along the axes through the origin world x is east and y north
  // in metres: h(x, 0) = 1000 x / (m per degree of longitude at 45 deg) and
  // h(0, y) = 2000 y / (m per degree of latitude).
  const auto dir = TempDir("plane");
  WriteGeoTiff(dir / "plane.tif", 6.99, 45.01, 1e-4, 1e-4, 200, 200,
               [](double lon, double lat) { return 1000.0 * (lon - 7.0) + 2000.0 * (lat - 45.0); });
  TerrainSpec terrain;
  terrain.dem_file = (dir / "plane.tif").string();
  terrain.dem_origin_lat_lon_deg = {45.0, 7.0};
  terrain.dem_subtract_minimum = false;
  HeightGrid grid(Eigen::Vector2d(-100.0, -100.0), 10.0, 21, 21, 0.0);
  const DemSampling sampling = AddDemLayer(terrain, &grid);
  EXPECT_TRUE(sampling.reprojected);
  EXPECT_NE(sampling.local_crs.find("+proj=tmerc"), std::string::npos) << sampling.local_crs;
  EXPECT_NEAR(grid.Node(10, 10), 0.0, 1e-9);
  for (int k = 0; k < 21; ++k) {
    const double d = -100.0 + 10.0 * k;
    EXPECT_NEAR(grid.Node(k, 10), 1000.0 * d / MetresPerDegreeLongitude(45.0), 2e-5) << "x " << d;
    EXPECT_NEAR(grid.Node(10, k), 2000.0 * d / MetresPerDegreeLatitude(45.0), 2e-5) << "y " << d;
  }
  // The same origin given in the raster's own coordinates (longitude, latitude) gives the same grid.
  TerrainSpec by_xy = terrain;
  by_xy.dem_origin_lat_lon_deg.clear();
  by_xy.dem_origin_xy = Eigen::Vector2d(7.0, 45.0);
  HeightGrid same(Eigen::Vector2d(-100.0, -100.0), 10.0, 21, 21, 0.0);
  AddDemLayer(by_xy, &same);
  for (std::size_t k = 0; k < grid.heights().size(); ++k) EXPECT_NEAR(same.heights()[k], grid.heights()[k], 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterGeographicTest, GivenRoughTerrainThenEveryNodeIsTheSourceSampledAtItsOwnInverseProjection) {
  // Given rough terrain on 2e-5 x 3e-5 degree cells around 46.52 N, 6.63 E.
  // When built on a 1.3 m grid (not aligned with anything), then each node
  // equals the raster sampled bilinearly by this test at the longitude and
  // latitude that the test's own transverse Mercator (k = 1, origin at the
  // corridor origin) gives for the node, within the warp's stated error.
  const auto dir = TempDir("rough");
  const auto height = [](double lon, double lat) {
    return 400.0 + 30.0 * std::sin(lon * 4000.0) * std::cos(lat * 3000.0) +
           5.0 * std::sin(lon * 21000.0 + lat * 17000.0);
  };
  const double lat0 = 46.5201;
  const double lon0 = 6.6302;
  const TestRaster raster = WriteGeoTiff(dir / "rough.tif", 6.6285, 46.5215, 3e-5, 2e-5, 110, 140, height);
  TerrainSpec terrain;
  terrain.dem_file = (dir / "rough.tif").string();
  terrain.dem_origin_lat_lon_deg = {lat0, lon0};
  terrain.dem_subtract_minimum = false;
  HeightGrid grid(Eigen::Vector2d(-60.3, -45.1), 1.3, 90, 70, 0.0);
  AddDemLayer(terrain, &grid);
  EXPECT_LT(LargestDifference(grid, raster, lat0, lon0), StatedWarpError(raster)) << "largest difference [m]";
  std::filesystem::remove_all(dir);
}

TEST(DemRasterGeographicTest, GivenATenKilometreCorridorThenTheApproximatedWarpIsWithinItsStatedError) {
  // Given rough terrain on 1 arc-second cells around 47 N and a corridor
  // 10 km long east-west (the rows of the warp, where a straight line
  // through the nodes' longitudes and latitudes is off by metres). When the
  // world is built, then every node equals the test's own bilinear sample
  // at the node's own inverse projection within the warp's stated error.
  const auto dir = TempDir("corridor");
  const auto height = [](double lon, double lat) {
    return 500.0 + 40.0 * std::sin(lon * 300.0) * std::cos(lat * 250.0) + 8.0 * std::sin(lon * 2100.0 + lat * 1700.0);
  };
  constexpr double kCell = 1.0 / 3600.0;
  const double lat0 = 47.0;
  const double lon0 = 6.0;
  const TestRaster raster =
      WriteGeoTiff(dir / "corridor.tif", lon0 - 300 * kCell, lat0 + 30 * kCell, kCell, kCell, 600, 60, height);
  TerrainSpec terrain;
  terrain.dem_file = (dir / "corridor.tif").string();
  terrain.dem_origin_lat_lon_deg = {lat0, lon0};
  terrain.dem_subtract_minimum = false;
  HeightGrid grid(Eigen::Vector2d(-5000.0, -300.0), 2.5, 4001, 241, 0.0);
  AddDemLayer(terrain, &grid);
  const double worst = LargestDifference(grid, raster, lat0, lon0, 3);
  EXPECT_LT(worst, StatedWarpError(raster)) << "largest difference [m]";
  // And the stated error is small on a real DEM's cells: within the 1e-6 m
  // of an exact transformation here, where the terrain climbs up to 7.9 m
  // from one cell to the next.
  EXPECT_LT(worst, 1e-6) << "largest difference [m]";
  std::filesystem::remove_all(dir);
}

TEST(DemRasterGeographicTest, GivenOneOrFourThreadsThenTheWarpedHeightsAreTheSameBitForBit) {
  // Given rough terrain in degrees warped onto a 240 x 180 node grid, when the
  // world is built in a task arena of 1 and of 4 threads (GDAL's warper then
  // splits the rows among 1 and 4 threads), then every node is equal (==),
  // and equal to the test's own sample at the node's inverse projection
  // within the warp's stated error.
  const auto dir = TempDir("threads");
  const auto height = [](double lon, double lat) {
    return 300.0 + 20.0 * std::sin(lon * 5000.0) * std::cos(lat * 2500.0) + 3.0 * std::cos(lon * 19000.0);
  };
  const TestRaster raster = WriteGeoTiff(dir / "rough.tif", 6.627, 46.5235, 2e-5, 2e-5, 300, 240, height);
  TerrainSpec terrain;
  terrain.dem_file = (dir / "rough.tif").string();
  terrain.dem_origin_lat_lon_deg = {46.5211, 6.6300};
  terrain.dem_subtract_minimum = false;
  const auto build = [&terrain](int threads) {
    HeightGrid grid(Eigen::Vector2d(-120.0, -90.0), 1.0, 240, 180, 0.0);
    tbb::task_arena(threads).execute([&] { AddDemLayer(terrain, &grid); });
    return grid;
  };
  const HeightGrid one = build(1);
  const HeightGrid four = build(4);
  ASSERT_EQ(one.heights().size(), four.heights().size());
  std::size_t different = 0;
  for (std::size_t k = 0; k < one.heights().size(); ++k) different += one.heights()[k] != four.heights()[k] ? 1 : 0;
  EXPECT_EQ(different, 0u) << "nodes differing between 1 and 4 threads";
  EXPECT_LT(LargestDifference(four, raster, 46.5211, 6.63, 7, 5), StatedWarpError(raster)) << "largest difference [m]";
  std::filesystem::remove_all(dir);
}

std::string RefusalOf(const TerrainSpec& terrain, HeightGrid grid) {
  try {
    AddDemLayer(terrain, &grid);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "accepted";
}

TEST(DemRasterGeographicTest, GivenAGeographicRasterThatMissesTheCorridorOrHasNoCrsThenRefusedSayingWhatToDo) {
  const auto dir = TempDir("refusals");
  const auto flat = [](double, double) { return 10.0; };
  WriteGeoTiff(dir / "small.tif", 6.99, 45.01, 1e-4, 1e-4, 20, 20, flat);
  TerrainSpec terrain;
  terrain.dem_file = (dir / "small.tif").string();
  terrain.dem_origin_lat_lon_deg = {45.0, 7.0};
  const HeightGrid grid(Eigen::Vector2d(-10.0, -10.0), 5.0, 5, 5, 0.0);
  // (7, 45) is the raster's south-east corner: the corridor leaves it.
  EXPECT_NE(RefusalOf(terrain, grid).find(terrain.dem_file + ": does not cover the corridor: world point ("),
            std::string::npos)
      << RefusalOf(terrain, grid);
  // The default origin dem_origin_xy = (0, 0) is longitude 0, latitude 0.
  terrain.dem_origin_lat_lon_deg.clear();
  EXPECT_NE(RefusalOf(terrain, grid).find("does not cover the corridor"), std::string::npos)
      << RefusalOf(terrain, grid);
  // Latitude and longitude cannot be placed on a raster without a CRS.
  WriteGeoTiff(dir / "no_crs.tif", 6.99, 45.01, 1e-4, 1e-4, 20, 20, flat, false);
  terrain.dem_file = (dir / "no_crs.tif").string();
  terrain.dem_origin_lat_lon_deg = {45.005, 6.995};
  EXPECT_NE(RefusalOf(terrain, grid)
                .find("has no CRS, so terrain.dem_origin_lat_lon_deg cannot be placed on it; give "
                      "terrain.dem_origin_xy"),
            std::string::npos)
      << RefusalOf(terrain, grid);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterGeographicTest, GivenNoDataUnderTheCorridorThenRefusedNamingTheCell) {
  const auto dir = TempDir("nodata");
  WriteGeoTiff(dir / "holes.tif", 6.99, 45.01, 1e-4, 1e-4, 200, 200, [](double lon, double lat) {
    return std::abs(lon - 7.00005) < 4e-5 && std::abs(lat - 45.00005) < 4e-5 ? -9999.0 : 5.0;
  });
  GDALDatasetH dataset = GDALOpen((dir / "holes.tif").c_str(), GA_Update);
  GDALSetRasterNoDataValue(GDALGetRasterBand(dataset, 1), -9999.0);
  GDALClose(dataset);
  TerrainSpec terrain;
  terrain.dem_file = (dir / "holes.tif").string();
  terrain.dem_origin_lat_lon_deg = {45.0, 7.0};
  const HeightGrid grid(Eigen::Vector2d(-20.0, -20.0), 5.0, 9, 9, 0.0);
  // Cell (100, 99): longitude 7.00005, latitude 45.00005 at its centre.
  EXPECT_NE(RefusalOf(terrain, grid).find("has a no-data cell at column 100, row 99 inside the corridor"),
            std::string::npos)
      << RefusalOf(terrain, grid);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridgeline::world
