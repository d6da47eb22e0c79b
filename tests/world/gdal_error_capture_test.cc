// GDAL's error reports end up in Ridgeline's own errors, once, and GDAL
// prints nothing of its own.
#include "world/gdal_error_capture.h"

#include <cpl_error.h>
#include <gdal.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "world/dem_raster.h"

namespace ridgeline::world {
namespace {

TEST(GdalErrorCaptureTest, GivenGdalFailuresThenTheyAreCollectedOnceAndNothingIsPrinted) {
  testing::internal::CaptureStderr();
  std::string failures;
  std::string suffix;
  {
    const GdalErrorCapture capture;
    CPLError(CE_Failure, CPLE_AppDefined, "first problem");
    CPLError(CE_Failure, CPLE_AppDefined, "first problem");
    CPLError(CE_Warning, CPLE_AppDefined, "a warning");
    CPLError(CE_Failure, CPLE_FileIO, "second problem");
    failures = capture.Failures();
    suffix = capture.Suffix();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(failures, "first problem; second problem");
  EXPECT_EQ(suffix, ": GDAL says: first problem; second problem");
  EXPECT_EQ(GdalErrorCapture().Suffix(), "");
}

TEST(GdalErrorCaptureTest, GivenATruncatedGeoTiffThenTheRefusalCarriesGdalsReasonAndStderrStaysEmpty) {
  // Given a 200 x 200 uncompressed GeoTIFF cut to a third of its bytes
  // (GDAL still opens it: the header is intact).
  GDALAllRegister();
  const auto dir = std::filesystem::temp_directory_path() / ("ridgeline_gdal_capture_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "cut.tif";
  GDALDatasetH dataset = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), 200, 200, 1, GDT_Float64, nullptr);
  double transform[6] = {0.0, 1.0, 0.0, 200.0, 0.0, -1.0};
  GDALSetGeoTransform(dataset, transform);
  std::vector<double> values(200 * 200, 3.0);
  ASSERT_EQ(
      GDALRasterIO(GDALGetRasterBand(dataset, 1), GF_Write, 0, 0, 200, 200, values.data(), 200, 200, GDT_Float64, 0, 0),
      CE_None);
  GDALClose(dataset);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 3);
  // When a corridor over its south half is built.
  TerrainSpec terrain;
  terrain.dem_file = path.string();
  terrain.dem_origin_xy = Eigen::Vector2d(10.5, 10.5);
  HeightGrid grid(Eigen::Vector2d::Zero(), 1.0, 100, 20, 0.0);
  testing::internal::CaptureStderr();
  std::string what = "accepted";
  try {
    AddDemLayer(terrain, &grid);
  } catch (const std::runtime_error& error) {
    what = error.what();
  }
  // Then the refusal names the file and quotes GDAL, and GDAL printed nothing.
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_NE(what.find("DEM " + path.string() + ": could not read band 1: GDAL says: "), std::string::npos) << what;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridgeline::world
