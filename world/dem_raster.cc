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
#include <map>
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

/// GDAL's ESRI ASCII grid driver does not return on some malformed grids
/// (a header declaring more cells than the file holds, a repeated or
/// mangled ncols/nrows, junk among the values: four different hangs found by
/// tests/fuzz/dem_fuzzer.cc). So a file GDAL would take for such a grid (it
/// starts, in any case, with one of the driver's header keywords) must be a
/// well-formed one before GDAL reads it: "keyword value" header lines, each
/// keyword once, ncols and nrows positive integers, a corner or centre in x
/// and y and a cell size, then exactly ncols x nrows numbers.
void CheckAsciiGrid(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::string start(16, '\0');
  file.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(file.gcount()));
  const auto lower = [](std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
  };
  static constexpr std::array<std::string_view, 10> kKeywords{
      "ncols", "nrows", "xllcorner", "xllcenter", "yllcorner", "yllcenter", "dx", "dy", "cellsize", "nodata_value"};
  const std::string start_lower = lower(start);
  if (std::none_of(kKeywords.begin(), kKeywords.end() - 1,
                   [&start_lower](std::string_view keyword) { return start_lower.starts_with(keyword); })) {
    return;
  }
  const auto number = [](const std::string& token, double* value) {
    char* end = nullptr;
    *value = std::strtod(token.c_str(), &end);
    return !token.empty() && end == token.c_str() + token.size();
  };
  file.clear();
  file.seekg(0);
  std::map<std::string, double> header;
  std::string token;
  bool have_token = false;
  while (file >> token) {
    const std::string keyword = lower(token);
    if (std::find(kKeywords.begin(), kKeywords.end(), keyword) == kKeywords.end()) {
      have_token = true;  // the first value
      break;
    }
    if (header.contains(keyword)) Fail(path, "ESRI ASCII grid header declares " + keyword + " twice");
    std::string value_token;
    double value = 0.0;
    if (!(file >> value_token) || !number(value_token, &value)) {
      Fail(path, "ESRI ASCII grid header: " + keyword + " needs a number, found \"" + value_token.substr(0, 32) + "\"");
    }
    header[keyword] = value;
  }
  const auto has = [&header](const char* keyword) { return header.contains(keyword); };
  for (const char* keyword : {"ncols", "nrows"}) {
    const double value = has(keyword) ? header[keyword] : 0.0;
    if (!has(keyword) || !(value >= 1.0 && value <= 1e9 && value == std::floor(value))) {
      Fail(path, std::string("ESRI ASCII grid header: ") + keyword + " must be a positive integer" +
                     (has(keyword) ? ", found " + FormatValue(value) : std::string(" and is missing")));
    }
  }
  if (!(has("xllcorner") || has("xllcenter")) || !(has("yllcorner") || has("yllcenter")) ||
      !(has("cellsize") || (has("dx") && has("dy")))) {
    Fail(path, "ESRI ASCII grid header needs xllcorner or xllcenter, yllcorner or yllcenter, and cellsize (or dx and dy)");
  }
  const double declared = header["ncols"] * header["nrows"];
  std::error_code error;
  const auto bytes = static_cast<double>(std::filesystem::file_size(path, error));
  if (!error && 2.0 * declared - 1.0 > bytes) {
    Fail(path, "ESRI ASCII grid header declares " + FormatValue(header["ncols"]) + " x " + FormatValue(header["nrows"]) +
                   " cells, more than its " + std::to_string(static_cast<long long>(bytes)) + " bytes can hold");
  }
  double values = 0.0;
  for (; have_token; have_token = static_cast<bool>(file >> token)) {
    double value = 0.0;
    if (!number(token, &value)) {
      Fail(path, "ESRI ASCII grid: value " + FormatValue(values + 1.0) + " is not a number: \"" + token.substr(0, 32) + "\"");
    }
    values += 1.0;
  }
  if (values != declared) {
    Fail(path, "ESRI ASCII grid holds " + FormatValue(values) + " values; its header declares " +
                   FormatValue(header["ncols"]) + " x " + FormatValue(header["nrows"]) + " = " + FormatValue(declared));
  }
}

}  // namespace

void AddDemLayer(const TerrainSpec& terrain, HeightGrid* grid) {
  const std::string& path = terrain.dem_file;
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  if (!std::filesystem::exists(path)) Fail(path, "no such file");
  CheckAsciiGrid(path);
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
