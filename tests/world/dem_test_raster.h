#pragma once
/// @file
/// What the DEM tests write and check against without going through
/// AddDemLayer: a north-up GeoTIFF of a height function, its own bilinear
/// sampling, and the local transverse Mercator written out as a PROJ string.
#include <cpl_conv.h>
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ridgeline::world::testing {

/// A fresh, empty directory of this process under the system's temp directory.
inline std::filesystem::path DemTestDir(const std::string& suite, const std::string& name) {
  auto path =
      std::filesystem::temp_directory_path() / ("ridgeline_" + suite + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

/// A north-up raster with its north-west corner at (west, north) and cells
/// of (dx, dy) in its CRS's units; cell (c, r) (r from the north) holds the
/// height of its centre.
struct TestRaster {
  double west = 0.0;
  double north = 0.0;
  double dx = 0.0;
  double dy = 0.0;
  int columns = 0;
  int rows = 0;
  std::vector<double> values;  // row-major, north first

  /// Bilinear value at (x, y) between cell centres, by hand.
  double Sample(double x, double y) const {
    const double pc = (x - west) / dx - 0.5;
    const double pr = (north - y) / dy - 0.5;
    const int c0 = static_cast<int>(std::floor(pc));
    const int r0 = static_cast<int>(std::floor(pr));
    const double fc = pc - c0;
    const double fr = pr - r0;
    auto v = [&](int c, int r) {
      return values[static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(c)];
    };
    const double top = v(c0, r0) + fc * (v(c0 + 1, r0) - v(c0, r0));
    const double bottom = v(c0, r0 + 1) + fc * (v(c0 + 1, r0 + 1) - v(c0, r0 + 1));
    return top + fr * (bottom - top);
  }
};

/// Writes height(x, y) at every cell centre as a float64 GeoTIFF in EPSG
/// `epsg` (0: no CRS) and returns what it wrote.
inline TestRaster WriteTestGeoTiff(const std::filesystem::path& path, int epsg, double west, double north, double dx,
                                   double dy, int columns, int rows,
                                   const std::function<double(double, double)>& height) {
  GDALAllRegister();
  TestRaster raster{west, north, dx, dy, columns, rows, {}};
  raster.values.reserve(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) raster.values.push_back(height(west + (c + 0.5) * dx, north - (r + 0.5) * dy));
  }
  GDALDatasetH dataset = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), columns, rows, 1, GDT_Float64, nullptr);
  double transform[6] = {west, dx, 0.0, north, 0.0, -dy};
  GDALSetGeoTransform(dataset, transform);
  if (epsg != 0) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    OSRImportFromEPSG(srs, epsg);
    char* wkt = nullptr;
    OSRExportToWkt(srs, &wkt);
    GDALSetProjection(dataset, wkt);
    CPLFree(wkt);
    OSRDestroySpatialReference(srs);
  }
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(dataset, 1), GF_Write, 0, 0, columns, rows, raster.values.data(), columns,
                         rows, GDT_Float64, 0, 0),
            CE_None);
  GDALClose(dataset);
  return raster;
}

/// Local transverse Mercator metres (k = 1, origin at lat0, lon0 on WGS 84,
/// written here as a PROJ string) to longitude, latitude [deg].
class InverseLocalMercator {
 public:
  InverseLocalMercator(double lat0_deg, double lon0_deg)
      : local_(OSRNewSpatialReference(nullptr)), geographic_(OSRNewSpatialReference(nullptr)) {
    const std::string proj = "+proj=tmerc +lat_0=" + std::to_string(lat0_deg) + " +lon_0=" + std::to_string(lon0_deg) +
                             " +k=1 +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs";
    EXPECT_EQ(OSRImportFromProj4(local_, proj.c_str()), OGRERR_NONE);
    OSRImportFromEPSG(geographic_, 4326);
    OSRSetAxisMappingStrategy(geographic_, OAMS_TRADITIONAL_GIS_ORDER);
    inverse_ = OCTNewCoordinateTransformation(local_, geographic_);
    EXPECT_NE(inverse_, nullptr);
  }
  ~InverseLocalMercator() {
    if (inverse_ != nullptr) OCTDestroyCoordinateTransformation(inverse_);
    OSRDestroySpatialReference(local_);
    OSRDestroySpatialReference(geographic_);
  }
  InverseLocalMercator(const InverseLocalMercator&) = delete;
  InverseLocalMercator& operator=(const InverseLocalMercator&) = delete;

  /// False when the transformation is missing or fails.
  bool operator()(double x_m, double y_m, double* lon_deg, double* lat_deg) const {
    *lon_deg = x_m;
    *lat_deg = y_m;
    return inverse_ != nullptr && OCTTransform(inverse_, 1, lon_deg, lat_deg, nullptr) != 0;
  }

 private:
  OGRSpatialReferenceH local_;
  OGRSpatialReferenceH geographic_;
  OGRCoordinateTransformationH inverse_ = nullptr;
};

}  // namespace ridgeline::world::testing
