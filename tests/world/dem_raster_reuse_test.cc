// The geographic DEM layer kept for the next build of the same corridor: a
// second build adds the same heights without warping again, any change to
// the files, the DEM fields or the grid samples afresh, and a projected
// layer is never kept. Heights are checked against the published lengths of
// a degree on WGS 84, as in dem_raster_geographic_test.cc.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "tests/world/dem_test_raster.h"
#include "world/dem_raster.h"

namespace ridgeline::world {
namespace {

using testing::DemTestDir;
using testing::WriteTestGeoTiff;

/// Metres per degree of longitude at latitude phi on WGS 84 (the series of
/// the standard geodesy tables: 111412.84 cos phi - 93.5 cos 3phi + 0.118 cos 5phi).
double MetresPerDegreeLongitude(double phi_deg) {
  const double phi = phi_deg * std::numbers::pi / 180.0;
  return 111412.84 * std::cos(phi) - 93.5 * std::cos(3 * phi) + 0.118 * std::cos(5 * phi);
}

/// h = slope (lon - 7) on 1e-4 degree cells around 45 N, 7 E (bilinear is
/// exact on it): h(x, 0) = slope x / (m per degree of longitude at 45 deg).
void WritePlane(const std::filesystem::path& path, double slope) {
  WriteTestGeoTiff(path, 4326, 6.99, 45.01, 1e-4, 1e-4, 200, 200,
                   [slope](double lon, double /*lat*/) { return slope * (lon - 7.0); });
}

/// Dates `path` a minute back, as a DEM on disk is: its layer may be kept.
void Age(const std::filesystem::path& path) {
  std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now() - std::chrono::minutes(1));
}

TerrainSpec Terrain(const std::filesystem::path& path) {
  TerrainSpec terrain;
  terrain.dem_file = path.string();
  terrain.dem_origin_lat_lon_deg = {45.0, 7.0};
  terrain.dem_subtract_minimum = false;
  return terrain;
}

/// `terrain`'s DEM layer on 21 x 21 nodes of 10 m, centred on the corridor
/// origin (x0 = y0 = -100 m), and how it was placed.
HeightGrid Sampled(const TerrainSpec& terrain, double x0 = -100.0, DemSampling* sampling = nullptr) {
  HeightGrid grid(Eigen::Vector2d(x0, -100.0), 10.0, 21, 21, 0.0);
  const DemSampling placed = AddDemLayer(terrain, &grid);
  if (sampling != nullptr) *sampling = placed;
  return grid;
}

/// Every node on y = 0 against slope x / (m per degree of longitude).
void ExpectPlane(const HeightGrid& grid, double slope) {
  for (int i = 0; i < grid.nx(); ++i) {
    const double x = grid.origin_xy_m().x() + i * grid.resolution_m();
    EXPECT_NEAR(grid.Node(i, 10), slope * x / MetresPerDegreeLongitude(45.0), 2e-5) << "x " << x;
  }
}

/// Since `before`: `sampled` layers sampled, none added from the kept one.
void ExpectSampledOnly(const DemLayerCounts& before, std::size_t sampled) {
  const DemLayerCounts now = CountDemLayers();
  EXPECT_EQ(now.sampled - before.sampled, sampled);
  EXPECT_EQ(now.reused, before.reused);
}

TEST(DemRasterReuseTest, GivenTheSameGeographicCorridorTwiceThenTheSecondAddsTheKeptHeights) {
  const auto dir = DemTestDir("dem_reuse", "same");
  WritePlane(dir / "plane.tif", 1000.0);
  Age(dir / "plane.tif");
  const TerrainSpec terrain = Terrain(dir / "plane.tif");
  const DemLayerCounts before = CountDemLayers();
  DemSampling sampled;
  const HeightGrid first = Sampled(terrain, -100.0, &sampled);
  DemSampling kept;
  const HeightGrid second = Sampled(terrain, -100.0, &kept);
  const DemLayerCounts after = CountDemLayers();
  EXPECT_EQ(after.sampled - before.sampled, 1U);
  EXPECT_EQ(after.reused - before.reused, 1U);
  EXPECT_EQ(first.heights(), second.heights());
  EXPECT_TRUE(kept.reprojected);
  EXPECT_EQ(kept.local_crs, sampled.local_crs);
  ExpectPlane(second, 1000.0);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterReuseTest, GivenTheMinimumSubtractedThenTheKeptLayerIsShiftedAsTheSampledOne) {
  // Given the plane with dem_subtract_minimum, sampled and then added from
  // the kept layer; then both equal (==) the plane sampled without it less
  // its lowest node.
  const auto dir = DemTestDir("dem_reuse", "minimum");
  WritePlane(dir / "plane.tif", 1000.0);
  Age(dir / "plane.tif");
  const HeightGrid plain = Sampled(Terrain(dir / "plane.tif"));
  TerrainSpec terrain = Terrain(dir / "plane.tif");
  terrain.dem_subtract_minimum = true;
  const DemLayerCounts before = CountDemLayers();
  const HeightGrid first = Sampled(terrain);
  const HeightGrid second = Sampled(terrain);
  const DemLayerCounts after = CountDemLayers();
  EXPECT_EQ(after.sampled - before.sampled, 1U);
  EXPECT_EQ(after.reused - before.reused, 1U);
  const double lowest = plain.min_height_m();
  EXPECT_LT(lowest, -1.0);
  for (std::size_t k = 0; k < plain.heights().size(); ++k) {
    EXPECT_EQ(first.heights()[k], plain.heights()[k] - lowest) << "node " << k;
    EXPECT_EQ(second.heights()[k], plain.heights()[k] - lowest) << "node " << k;
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterReuseTest, GivenTheRasterRewrittenThenItIsSampledAgain) {
  const auto dir = DemTestDir("dem_reuse", "rewritten");
  const auto path = dir / "plane.tif";
  WritePlane(path, 1000.0);
  Age(path);
  const TerrainSpec terrain = Terrain(path);
  ExpectPlane(Sampled(terrain), 1000.0);
  const auto written = std::filesystem::last_write_time(path);
  WritePlane(path, -3000.0);  // the same size
  std::filesystem::last_write_time(path, written + std::chrono::seconds(2));
  const DemLayerCounts before = CountDemLayers();
  const HeightGrid second = Sampled(terrain);
  ExpectSampledOnly(before, 1U);
  ExpectPlane(second, -3000.0);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterReuseTest, GivenAnotherGridOrVerticalScaleThenItIsSampledAgain) {
  const auto dir = DemTestDir("dem_reuse", "other");
  WritePlane(dir / "plane.tif", 1000.0);
  Age(dir / "plane.tif");
  TerrainSpec terrain = Terrain(dir / "plane.tif");
  ExpectPlane(Sampled(terrain), 1000.0);
  const DemLayerCounts before = CountDemLayers();
  const HeightGrid shifted = Sampled(terrain, -95.0);
  ExpectPlane(shifted, 1000.0);
  terrain.dem_vertical_scale = 2.0;
  const HeightGrid scaled = Sampled(terrain);
  ExpectPlane(scaled, 2000.0);
  ExpectSampledOnly(before, 2U);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterReuseTest, GivenAVrtWhoseRawSourceChangedThenItIsSampledAgain) {
  const auto dir = DemTestDir("dem_reuse", "vrt");
  constexpr int kSide = 200;
  const auto write_raw = [&dir](float height) {
    const std::vector<float> cells(static_cast<std::size_t>(kSide) * kSide, height);
    std::FILE* file = std::fopen((dir / "dem.f32").c_str(), "wb");
    ASSERT_NE(file, nullptr);
    ASSERT_EQ(std::fwrite(cells.data(), sizeof(float), cells.size(), file), cells.size());
    ASSERT_EQ(std::fclose(file), 0);
  };
  write_raw(100.0F);
  std::ofstream(dir / "dem.vrt") << "<VRTDataset rasterXSize=\"" << kSide << "\" rasterYSize=\"" << kSide
                                 << "\">\n  <SRS>EPSG:4326</SRS>\n  <GeoTransform>6.99, 0.0001, 0, 45.01, 0, "
                                 << "-0.0001</GeoTransform>\n"
                                 << "  <VRTRasterBand dataType=\"Float32\" band=\"1\" subClass=\"VRTRawRasterBand\">\n"
                                 << "    <SourceFilename relativetoVRT=\"1\">dem.f32</SourceFilename>\n"
                                 << "    <ImageOffset>0</ImageOffset><PixelOffset>4</PixelOffset><LineOffset>"
                                 << 4 * kSide << "</LineOffset>\n  </VRTRasterBand>\n</VRTDataset>\n";
  Age(dir / "dem.f32");
  Age(dir / "dem.vrt");
  const TerrainSpec terrain = Terrain(dir / "dem.vrt");
  const HeightGrid first = Sampled(terrain);
  EXPECT_EQ(first.Node(3, 4), 100.0);
  const auto written = std::filesystem::last_write_time(dir / "dem.f32");
  write_raw(250.0F);  // the VRT itself unchanged
  std::filesystem::last_write_time(dir / "dem.f32", written + std::chrono::seconds(2));
  const HeightGrid second = Sampled(terrain);
  EXPECT_EQ(second.Node(3, 4), 250.0);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterReuseTest, GivenARasterWrittenJustNowThenItsLayerIsNotKept) {
  // Modified again within the file system's timestamp granularity, it could
  // keep its size and modification time: it is warped every time until it
  // has settled.
  const auto dir = DemTestDir("dem_reuse", "fresh");
  WritePlane(dir / "plane.tif", 1000.0);
  const TerrainSpec terrain = Terrain(dir / "plane.tif");
  const DemLayerCounts before = CountDemLayers();
  for (int k = 0; k < 2; ++k) {
    const HeightGrid grid = Sampled(terrain);
    ExpectPlane(grid, 1000.0);
  }
  ExpectSampledOnly(before, 2U);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterReuseTest, GivenAProjectedRasterThenItsLayerIsSampledEveryTime) {
  const auto dir = DemTestDir("dem_reuse", "projected");
  WriteTestGeoTiff(dir / "utm.tif", 32632, 500000.0, 5200000.0, 1.0, 1.0, 40, 30,
                   [](double x, double /*y*/) { return 0.5 * (x - 500000.0); });
  TerrainSpec terrain;
  terrain.dem_file = (dir / "utm.tif").string();
  terrain.dem_origin_xy = Eigen::Vector2d(500005.0, 5199975.0);
  terrain.dem_subtract_minimum = false;
  Age(dir / "utm.tif");
  const DemLayerCounts before = CountDemLayers();
  for (int k = 0; k < 2; ++k) {
    HeightGrid grid(Eigen::Vector2d::Zero(), 0.5, 41, 31, 0.0);
    AddDemLayer(terrain, &grid);
    EXPECT_DOUBLE_EQ(grid.Node(4, 0), 0.5 * 7.0);  // world x = 2 m is raster x = 7 m from its west edge
  }
  ExpectSampledOnly(before, 2U);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridgeline::world
