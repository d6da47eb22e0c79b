// A DEM under a world frame turned by terrain.dem_rotation_deg, checked
// against the test's own rotation and bilinear sampling of the raster it
// writes (and, for a geographic raster, the test's own transverse Mercator).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/world/dem_test_raster.h"
#include "world/dem_raster.h"
#include "world/world_geometry.h"
#include "world/world_spec.h"

namespace ridgeline::world {
namespace {

using testing::InverseLocalMercator;
using testing::TestRaster;

std::filesystem::path TempDir(const std::string& name) { return testing::DemTestDir("dem_turned_test", name); }

TestRaster WriteGeoTiff(const std::filesystem::path& path, int epsg, double west, double north, double cell,
                        int columns, int rows, const std::function<double(double, double)>& height) {
  return testing::WriteTestGeoTiff(path, epsg, west, north, cell, cell, columns, rows, height);
}

double Rough(double x, double y) {
  return 50.0 + 3.0 * std::sin(0.37 * x) * std::cos(0.23 * y) + 0.8 * std::sin(1.9 * x + 1.3 * y);
}

/// World (x, y) turned by `degrees` from the raster's x axis toward its y axis.
Eigen::Vector2d Turned(double degrees, double x, double y) {
  const double a = degrees * std::numbers::pi / 180.0;
  return {std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y};
}

TEST(DemRasterTurnedTest, GivenAProjectedRasterThenEveryNodeIsTheRasterAtItsTurnedPoint) {
  // Given rough terrain on 0.7 m cells in UTM 32N, when a 0.3 m grid is built
  // with the world frame turned by 30, 90, -135 and 200 degrees about an
  // origin inside it, then each node equals this test's bilinear sample of
  // the raster at origin + R (x, y).
  const auto dir = TempDir("projected");
  const TestRaster raster = WriteGeoTiff(dir / "rough.tif", 32632, 300000.0, 5150100.0, 0.7, 150, 140, Rough);
  const Eigen::Vector2d origin(300052.3, 5150051.9);
  for (const double degrees : {30.0, 90.0, -135.0, 200.0}) {
    TerrainSpec terrain;
    terrain.dem_file = (dir / "rough.tif").string();
    terrain.dem_origin_xy = origin;
    terrain.dem_subtract_minimum = false;
    terrain.dem_rotation_deg = degrees;
    HeightGrid grid(Eigen::Vector2d(-21.1, -13.4), 0.3, 140, 90, 0.0);
    AddDemLayer(terrain, &grid);
    double worst = 0.0;
    for (int j = 0; j < grid.ny(); ++j) {
      for (int i = 0; i < grid.nx(); ++i) {
        const Eigen::Vector2d p = origin + Turned(degrees, grid.origin_xy_m().x() + i * grid.resolution_m(),
                                                  grid.origin_xy_m().y() + j * grid.resolution_m());
        worst = std::max(worst, std::abs(grid.Node(i, j) - raster.Sample(p.x(), p.y())));
      }
    }
    EXPECT_LT(worst, 1e-9) << degrees << " degrees: largest difference [m]";
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTurnedTest, GivenALongDiagonalCorridorThenItIsReadInBlocksAndEveryNodeIsExact) {
  // Given a 2000 x 2000 cell raster of 1 m and a 2.6 km corridor along its
  // diagonal (turned 45 degrees): the bounding box of the corridor in the
  // raster holds 3.4 M cells, more than one block's window may. When built,
  // then every node equals the test's own sample.
  const auto dir = TempDir("diagonal");
  const TestRaster raster = WriteGeoTiff(dir / "large.tif", 32632, 400000.0, 5200000.0, 1.0, 2000, 2000, Rough);
  const Eigen::Vector2d origin(400000.0 + 1000.0, 5200000.0 - 1000.0);
  TerrainSpec terrain;
  terrain.dem_file = (dir / "large.tif").string();
  terrain.dem_origin_xy = origin;
  terrain.dem_subtract_minimum = false;
  terrain.dem_rotation_deg = 45.0;
  HeightGrid grid(Eigen::Vector2d(-1300.0, -2.0), 0.5, 5201, 9, 0.0);
  AddDemLayer(terrain, &grid);
  double worst = 0.0;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      const Eigen::Vector2d p = origin + Turned(45.0, grid.origin_xy_m().x() + i * grid.resolution_m(),
                                                grid.origin_xy_m().y() + j * grid.resolution_m());
      worst = std::max(worst, std::abs(grid.Node(i, j) - raster.Sample(p.x(), p.y())));
    }
  }
  EXPECT_LT(worst, 1e-9) << "largest difference [m]";
  // A 3 km corridor leaves the raster: refused, naming a world point.
  terrain.dem_rotation_deg = -45.0;
  HeightGrid outside(Eigen::Vector2d(-1500.0, -2.0), 0.5, 6001, 9, 0.0);
  try {
    AddDemLayer(terrain, &outside);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("does not cover the corridor: world point ("), std::string::npos)
        << error.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTurnedTest, GivenAGeographicRasterThenEveryNodeIsTheRasterAtItsTurnedProjectedPoint) {
  // Given rough terrain in EPSG:4326, when built with the world frame turned
  // by 57 degrees, then each node equals the test's own sample at the
  // longitude and latitude of R (x, y) in the test's own transverse Mercator.
  const auto dir = TempDir("geographic");
  const auto degrees_rough = [](double lon, double lat) { return Rough(lon * 80000.0, lat * 110000.0); };
  const TestRaster raster = WriteGeoTiff(dir / "rough.tif", 4326, 6.628, 46.5225, 1.5e-5, 200, 200, degrees_rough);
  const double lat0 = 46.521;
  const double lon0 = 6.6295;
  TerrainSpec terrain;
  terrain.dem_file = (dir / "rough.tif").string();
  terrain.dem_origin_lat_lon_deg = {lat0, lon0};
  terrain.dem_subtract_minimum = false;
  terrain.dem_rotation_deg = 57.0;
  HeightGrid grid(Eigen::Vector2d(-40.0, -25.0), 0.9, 90, 55, 0.0);
  AddDemLayer(terrain, &grid);
  const InverseLocalMercator inverse(lat0, lon0);
  double worst = 0.0;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      const Eigen::Vector2d p = Turned(57.0, grid.origin_xy_m().x() + i * grid.resolution_m(),
                                       grid.origin_xy_m().y() + j * grid.resolution_m());
      double lon = 0.0;
      double lat = 0.0;
      ASSERT_TRUE(inverse(p.x(), p.y(), &lon, &lat));
      worst = std::max(worst, std::abs(grid.Node(i, j) - raster.Sample(lon, lat)));
    }
  }
  EXPECT_LT(worst, 1e-6) << "largest difference [m]";
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTurnedTest, GivenARotationOutsideAFullTurnOrNotANumberThenTheSpecIsRefusedAtItsPath) {
  for (const double bad : {361.0, -400.0, std::nan("")}) {
    TerrainSpec terrain;
    terrain.dem_rotation_deg = bad;
    const FieldErrors errors = terrain.Validate();
    ASSERT_EQ(errors.size(), 1u) << bad;
    EXPECT_EQ(errors.front().path, "dem_rotation_deg");
  }
  TerrainSpec terrain;
  terrain.dem_rotation_deg = -360.0;
  EXPECT_TRUE(terrain.Validate().empty());
}

}  // namespace
}  // namespace ridgeline::world
