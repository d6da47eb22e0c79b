// A DEM under a world frame turned by terrain.dem_rotation_deg, checked
// against the test's own rotation and bilinear sampling of the raster it
// writes (and, for a geographic raster, the test's own transverse Mercator).
#include <cpl_conv.h>
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "world/dem_raster.h"
#include "world/world_geometry.h"
#include "world/world_spec.h"

namespace ridgeline::world {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  auto path =
      std::filesystem::temp_directory_path() / ("ridgeline_dem_turned_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

/// A north-up raster with its north-west corner at (west, north), square
/// cells of `cell`; cell (c, r) (r from the north) holds height(x, y) of its
/// centre, stored as float32 and kept here as stored.
struct TestRaster {
  double west = 0.0;
  double north = 0.0;
  double cell = 0.0;
  int columns = 0;
  int rows = 0;
  std::vector<float> values;  // row-major, north first

  /// Bilinear value at (x, y) between cell centres, by hand.
  double Sample(double x, double y) const {
    const double pc = (x - west) / cell - 0.5;
    const double pr = (north - y) / cell - 0.5;
    const int c0 = static_cast<int>(std::floor(pc));
    const int r0 = static_cast<int>(std::floor(pr));
    const double fc = pc - c0;
    const double fr = pr - r0;
    auto v = [&](int c, int r) {
      return static_cast<double>(
          values[static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(c)]);
    };
    return (1.0 - fr) * ((1.0 - fc) * v(c0, r0) + fc * v(c0 + 1, r0)) +
           fr * ((1.0 - fc) * v(c0, r0 + 1) + fc * v(c0 + 1, r0 + 1));
  }
};

TestRaster WriteGeoTiff(const std::filesystem::path& path, int epsg, double west, double north, double cell,
                        int columns, int rows, const std::function<double(double, double)>& height) {
  GDALAllRegister();
  TestRaster raster{west, north, cell, columns, rows, {}};
  raster.values.reserve(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c)
      raster.values.push_back(static_cast<float>(height(west + (c + 0.5) * cell, north - (r + 0.5) * cell)));
  }
  GDALDatasetH dataset = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), columns, rows, 1, GDT_Float32, nullptr);
  double transform[6] = {west, cell, 0.0, north, 0.0, -cell};
  GDALSetGeoTransform(dataset, transform);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(srs, epsg);
  char* wkt = nullptr;
  OSRExportToWkt(srs, &wkt);
  GDALSetProjection(dataset, wkt);
  CPLFree(wkt);
  OSRDestroySpatialReference(srs);
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(dataset, 1), GF_Write, 0, 0, columns, rows, raster.values.data(), columns,
                         rows, GDT_Float32, 0, 0),
            CE_None);
  GDALClose(dataset);
  return raster;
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
  OGRSpatialReferenceH local = OSRNewSpatialReference(nullptr);
  const std::string proj = "+proj=tmerc +lat_0=" + std::to_string(lat0) + " +lon_0=" + std::to_string(lon0) +
                           " +k=1 +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs";
  ASSERT_EQ(OSRImportFromProj4(local, proj.c_str()), OGRERR_NONE);
  OGRSpatialReferenceH geographic = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(geographic, 4326);
  OSRSetAxisMappingStrategy(geographic, OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformationH inverse = OCTNewCoordinateTransformation(local, geographic);
  ASSERT_NE(inverse, nullptr);
  double worst = 0.0;
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      const Eigen::Vector2d p = Turned(57.0, grid.origin_xy_m().x() + i * grid.resolution_m(),
                                       grid.origin_xy_m().y() + j * grid.resolution_m());
      double lon = p.x();
      double lat = p.y();
      ASSERT_TRUE(OCTTransform(inverse, 1, &lon, &lat, nullptr));
      worst = std::max(worst, std::abs(grid.Node(i, j) - raster.Sample(lon, lat)));
    }
  }
  EXPECT_LT(worst, 1e-6) << "largest difference [m]";
  OCTDestroyCoordinateTransformation(inverse);
  OSRDestroySpatialReference(local);
  OSRDestroySpatialReference(geographic);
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
