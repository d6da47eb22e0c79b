#include "world/dem_raster.h"

#include <gdal.h>
#include <ogr_srs_api.h>
#include <cpl_conv.h>
#include <cpl_error.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ridgeline::world {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw std::runtime_error("DEM " + path + ": " + message);
}

struct DatasetCloser {
  void operator()(void* dataset) const { GDALClose(static_cast<GDALDatasetH>(dataset)); }
};

/// GDAL's ESRI ASCII grid driver trusts the header's size: a header that
/// declares more cells than the file holds sent it into a search that did not
/// end (found by tests/fuzz/dem_fuzzer.cc, three times). So a file GDAL would
/// take for such a grid (it starts with one of the driver's header keywords,
/// in any case) is read the way the driver reads its header (whitespace
/// tokens; the first "ncols" / "nrows" token, in any case, followed by its
/// value) and refused when it declares ncols or nrows twice or not at all, or
/// more cells than its bytes can hold (each value takes at least one
/// character and one separator).
void CheckAsciiGridSize(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::string header(4096, '\0');
  file.read(header.data(), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(file.gcount()));
  std::string lower = header;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static constexpr std::array<std::string_view, 9> kHeaderKeywords{
      "ncols", "nrows", "xllcorner", "xllcenter", "yllcorner", "yllcenter", "dx", "dy", "cellsize"};
  if (std::none_of(kHeaderKeywords.begin(), kHeaderKeywords.end(),
                   [&lower](std::string_view keyword) { return lower.starts_with(keyword); })) {
    return;
  }
  std::vector<std::string> tokens;
  std::istringstream stream(lower);
  for (std::string token; tokens.size() < 64 && stream >> token;) tokens.push_back(token);
  double columns = 0.0;
  double rows = 0.0;
  for (const char* keyword : {"ncols", "nrows"}) {
    const auto count = std::count(tokens.begin(), tokens.end(), keyword);
    if (count > 1) Fail(path, std::string("ESRI ASCII grid header declares ") + keyword + " twice");
    const auto found = std::find(tokens.begin(), tokens.end(), keyword);
    double value = 0.0;
    if (found != tokens.end() && found + 1 != tokens.end()) value = std::strtod((found + 1)->c_str(), nullptr);
    (std::string_view(keyword) == "ncols" ? columns : rows) = value;
  }
  std::error_code error;
  const auto bytes = static_cast<double>(std::filesystem::file_size(path, error));
  if (error) return;
  if (!(columns >= 1.0 && rows >= 1.0) || 2.0 * columns * rows - 1.0 > bytes) {
    Fail(path, "ESRI ASCII grid header declares " + FormatValue(columns) + " x " + FormatValue(rows) +
                   " cells, more than its " + std::to_string(static_cast<long long>(bytes)) + " bytes can hold");
  }
}

}  // namespace

void AddDemLayer(const TerrainSpec& terrain, HeightGrid* grid) {
  const std::string& path = terrain.dem_file;
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  if (!std::filesystem::exists(path)) Fail(path, "no such file");
  CheckAsciiGridSize(path);
  CPLPushErrorHandler(CPLQuietErrorHandler);
  GDALDatasetH raw = GDALOpen(path.c_str(), GA_ReadOnly);
  const std::string gdal_message = CPLGetLastErrorMsg();
  CPLPopErrorHandler();
  if (raw == nullptr) {
    Fail(path, "not a raster GDAL can read (GeoTIFF, ESRI ASCII grid, DTED, SRTM HGT, ...)" +
                   (gdal_message.empty() ? std::string() : ": " + gdal_message));
  }
  const std::unique_ptr<void, DatasetCloser> dataset(raw);
  if (GDALGetRasterCount(raw) < 1) Fail(path, "has no raster band");
  double transform[6];
  if (GDALGetGeoTransform(raw, transform) != CE_None) Fail(path, "has no georeferencing (geotransform)");
  if (transform[2] != 0.0 || transform[4] != 0.0) Fail(path, "is rotated; only north-up rasters are supported");
  if (!std::all_of(transform, transform + 6, [](double v) { return std::isfinite(v); }) || transform[1] <= 0.0 ||
      transform[5] == 0.0) {
    Fail(path, "has a degenerate geotransform (pixel size zero, negative width or not finite)");
  }

  // Horizontal units: a projected CRS in metres (or feet, converted); a
  // geographic CRS (degrees) is refused, since the world grid is metric.
  double horizontal_to_m = 1.0;
  const char* wkt = GDALGetProjectionRef(raw);
  if (wkt != nullptr && wkt[0] != '\0') {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(wkt);
    if (srs != nullptr) {
      const bool geographic = OSRIsGeographic(srs) != 0;
      if (!geographic && OSRIsProjected(srs)) horizontal_to_m = OSRGetLinearUnits(srs, nullptr);
      OSRDestroySpatialReference(srs);
      if (geographic) Fail(path, "is in a geographic CRS (degrees); reproject it to a metric CRS (e.g. UTM) first");
    }
  }
  if (!std::isfinite(horizontal_to_m) || horizontal_to_m <= 0.0) Fail(path, "has a CRS whose linear unit is not a positive length");
  GDALRasterBandH band = GDALGetRasterBand(raw, 1);
  double vertical_to_m = 1.0;
  const std::string unit = GDALGetRasterUnitType(band);
  if (unit == "ft" || unit == "foot" || unit == "feet") vertical_to_m = 0.3048;
  if (unit == "US survey foot") vertical_to_m = 1200.0 / 3937.0;
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);

  const int columns = GDALGetRasterXSize(raw);
  const int rows = GDALGetRasterYSize(raw);
  if (columns < 1 || rows < 1) Fail(path, "has an empty raster");
  if (grid->nx() < 1 || grid->ny() < 1) return;
  // Continuous pixel coordinates, relative to pixel centres, of every node
  // column (x depends on i only) and row (y on j only); each must lie within
  // the raster's cell centres.
  const double h = grid->resolution_m();
  auto world_x = [&](int i) { return grid->origin_xy_m().x() + i * h; };
  auto world_y = [&](int j) { return grid->origin_xy_m().y() + j * h; };
  constexpr double kSlack = 1e-9;
  std::vector<double> pixel_column(static_cast<std::size_t>(grid->nx()));
  std::vector<double> pixel_row(static_cast<std::size_t>(grid->ny()));
  auto outside = [&](int i, int j) {
    Fail(path, "does not cover the corridor: world point (" + FormatValue(world_x(i)) + ", " + FormatValue(world_y(j)) +
                   ") is outside the raster's cell centres");
  };
  for (int i = 0; i < grid->nx(); ++i) {
    const double x = terrain.dem_origin_xy.x() + world_x(i) / horizontal_to_m;
    const double pc = (x - transform[0]) / transform[1] - 0.5;
    if (!(pc >= -kSlack && pc <= columns - 1 + kSlack)) outside(i, 0);
    pixel_column[static_cast<std::size_t>(i)] = pc;
  }
  for (int j = 0; j < grid->ny(); ++j) {
    const double y = terrain.dem_origin_xy.y() + world_y(j) / horizontal_to_m;
    const double pr = (y - transform[3]) / transform[5] - 0.5;
    if (!(pr >= -kSlack && pr <= rows - 1 + kSlack)) outside(0, j);
    pixel_row[static_cast<std::size_t>(j)] = pr;
  }
  // Bilinear cell of a pixel coordinate: the lower of the two centres it lies between.
  auto lower = [](double p, int count) { return std::clamp(static_cast<int>(std::floor(p)), 0, std::max(0, count - 2)); };
  const auto [column_low, column_high] = std::minmax_element(pixel_column.begin(), pixel_column.end());
  const auto [row_low, row_high] = std::minmax_element(pixel_row.begin(), pixel_row.end());
  // Only the window under the corridor is read (a DEM may be far larger).
  const int window_column = lower(*column_low, columns);
  const int window_row = lower(*row_low, rows);
  const int window_columns = std::min(lower(*column_high, columns) + 1, columns - 1) - window_column + 1;
  const int window_rows = std::min(lower(*row_high, rows) + 1, rows - 1) - window_row + 1;
  const std::size_t window_cells = static_cast<std::size_t>(window_columns) * static_cast<std::size_t>(window_rows);
  if (window_cells > kMaxDemWindowCells) {
    Fail(path, "the corridor covers " + std::to_string(window_columns) + " x " + std::to_string(window_rows) +
                   " raster cells, more than " + std::to_string(kMaxDemWindowCells) + "; resample the DEM coarser");
  }
  std::vector<double> values(window_cells);
  if (GDALRasterIO(band, GF_Read, window_column, window_row, window_columns, window_rows, values.data(), window_columns,
                   window_rows, GDT_Float64, 0, 0) != CE_None) {
    Fail(path, "could not read band 1: " + std::string(CPLGetLastErrorMsg()));
  }
  auto value = [&](int c, int r) {
    const double v = values[static_cast<std::size_t>(r - window_row) * static_cast<std::size_t>(window_columns) +
                            static_cast<std::size_t>(c - window_column)];
    if ((has_nodata != 0 && v == nodata) || !std::isfinite(v)) {
      Fail(path, "has a no-data cell at column " + std::to_string(c) + ", row " + std::to_string(r) + " inside the corridor");
    }
    return v;
  };

  std::vector<double> sampled(grid->heights().size());
  double lowest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < grid->ny(); ++j) {
    for (int i = 0; i < grid->nx(); ++i) {
      const double pc = pixel_column[static_cast<std::size_t>(i)];
      const double pr = pixel_row[static_cast<std::size_t>(j)];
      const int c0 = lower(pc, columns);
      const int r0 = lower(pr, rows);
      const int c1 = std::min(c0 + 1, columns - 1);
      const int r1 = std::min(r0 + 1, rows - 1);
      const double fc = std::clamp(pc - c0, 0.0, 1.0);
      const double fr = std::clamp(pr - r0, 0.0, 1.0);
      const double top = value(c0, r0) + fc * (value(c1, r0) - value(c0, r0));
      const double bottom = value(c0, r1) + fc * (value(c1, r1) - value(c0, r1));
      const double metres = (top + fr * (bottom - top)) * vertical_to_m * terrain.dem_vertical_scale +
                            terrain.dem_vertical_offset_m;
      if (!std::isfinite(metres)) {
        Fail(path, "height at world point (" + FormatValue(world_x(i)) + ", " + FormatValue(world_y(j)) +
                       ") is not finite after scaling");
      }
      sampled[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid->nx()) + static_cast<std::size_t>(i)] = metres;
      lowest = std::min(lowest, metres);
    }
  }
  const double shift = terrain.dem_subtract_minimum ? lowest : 0.0;
  for (int j = 0; j < grid->ny(); ++j) {
    for (int i = 0; i < grid->nx(); ++i) {
      grid->Node(i, j) += sampled[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid->nx()) + static_cast<std::size_t>(i)] - shift;
    }
  }
}

}  // namespace ridgeline::world
