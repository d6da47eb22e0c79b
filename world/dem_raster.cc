#include "world/dem_raster.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <gdalwarper.h>
#include <ogr_srs_api.h>
#include <sys/stat.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/huge_pages.h"
#include "world/gdal_error_capture.h"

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
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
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
    Fail(path,
         "ESRI ASCII grid header needs xllcorner or xllcenter, yllcorner or yllcenter, and cellsize (or dx and dy)");
  }
  const double declared = header["ncols"] * header["nrows"];
  std::error_code error;
  const auto bytes = static_cast<double>(std::filesystem::file_size(path, error));
  if (!error && 2.0 * declared - 1.0 > bytes) {
    Fail(path, "ESRI ASCII grid header declares " + FormatValue(header["ncols"]) + " x " +
                   FormatValue(header["nrows"]) + " cells, more than its " +
                   std::to_string(static_cast<long long>(bytes)) + " bytes can hold");
  }
  double values = 0.0;
  for (; have_token; have_token = static_cast<bool>(file >> token)) {
    double value = 0.0;
    if (!number(token, &value)) {
      Fail(path,
           "ESRI ASCII grid: value " + FormatValue(values + 1.0) + " is not a number: \"" + token.substr(0, 32) + "\"");
    }
    values += 1.0;
  }
  if (values != declared) {
    Fail(path, "ESRI ASCII grid holds " + FormatValue(values) + " values; its header declares " +
                   FormatValue(header["ncols"]) + " x " + FormatValue(header["nrows"]) + " = " + FormatValue(declared));
  }
}

struct SrsDestroyer {
  void operator()(void* srs) const { OSRDestroySpatialReference(static_cast<OGRSpatialReferenceH>(srs)); }
};
using Srs = std::unique_ptr<void, SrsDestroyer>;

/// A spatial reference with x = easting / longitude and y = northing / latitude.
Srs MakeSrs(const char* wkt) {
  Srs srs(OSRNewSpatialReference(wkt));
  if (srs) OSRSetAxisMappingStrategy(static_cast<OGRSpatialReferenceH>(srs.get()), OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

std::string ExportWkt(OGRSpatialReferenceH srs) {
  char* text = nullptr;
  std::string wkt;
  if (OSRExportToWkt(srs, &text) == OGRERR_NONE && text != nullptr) wkt = text;
  CPLFree(text);
  return wkt;
}

/// The open raster and what AddDemLayer reads of it.
struct Raster {
  std::string path;
  GDALDatasetH dataset = nullptr;
  GDALRasterBandH band = nullptr;
  int columns = 0;
  int rows = 0;
  double transform[6] = {};
  int has_nodata = 0;
  double nodata = 0.0;
};

/// Reads the window [column, column + columns) x [row, row + rows) of band 1,
/// row-major; refuses one larger than kMaxDemWindowCells.
std::vector<double> ReadWindow(const Raster& raster, int column, int row, int columns, int rows,
                               const GdalErrorCapture& gdal) {
  const std::size_t cells = static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
  if (cells > kMaxDemWindowCells) {
    Fail(raster.path, "the corridor covers " + std::to_string(columns) + " x " + std::to_string(rows) +
                          " raster cells, more than " + std::to_string(kMaxDemWindowCells) +
                          "; resample the DEM coarser");
  }
  std::vector<double> values = HugePageVector<double>(cells);
  if (GDALRasterIO(raster.band, GF_Read, column, row, columns, rows, values.data(), columns, rows, GDT_Float64, 0, 0) !=
      CE_None) {
    Fail(raster.path, "could not read band 1" + gdal.Suffix());
  }
  return values;
}

[[noreturn]] void NoData(const Raster& raster, int column, int row) {
  Fail(raster.path, "has a no-data cell at column " + std::to_string(column) + ", row " + std::to_string(row) +
                        " inside the corridor");
}

/// Refuses the no-data or non-finite value `v` of cell (column, row).
inline void RequireData(const Raster& raster, double v, int column, int row) {
  if ((raster.has_nodata != 0 && v == raster.nodata) || !std::isfinite(v)) NoData(raster, column, row);
}

/// Refuses the first no-data or non-finite cell, in row-major order, of the
/// window read at (column, row) with `columns` cells a row.
void RequireWindowData(const Raster& raster, const std::vector<double>& window, int column, int row, int columns) {
  for (std::size_t k = 0; k < window.size(); ++k) {
    RequireData(raster, window[k], column + static_cast<int>(k % static_cast<std::size_t>(columns)),
                row + static_cast<int>(k / static_cast<std::size_t>(columns)));
  }
}

/// Threads a world build may use: those of the task arena it runs in (every
/// core outside a campaign; the campaign's --threads inside one).
int BuildThreads() { return std::max(1, tbb::this_task_arena::max_concurrency()); }

/// Calls row(j) for j in [0, rows), spread over the arena's threads. The
/// calling thread takes no unrelated task while it waits, and the loop has
/// a context of its own: a campaign cancelling its flights (one of them
/// threw) cannot stop it part-way and leave a flight a part-built world.
template <class Row>
void ForEachRow(int rows, const Row& row) {
  tbb::this_task_arena::isolate([&] {
    tbb::task_group_context own(tbb::task_group_context::isolated);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, rows, 16),
        [&](const tbb::blocked_range<int>& range) {
          for (int j = range.begin(); j != range.end(); ++j) row(j);
        },
        own);
  });
}

/// Bilinear cell of a pixel coordinate (relative to cell centres): the lower
/// of the two centres it lies between.
int LowerCentre(double p, int count) { return std::clamp(static_cast<int>(std::floor(p)), 0, std::max(0, count - 2)); }

/// Bilinear value between cells v00, v10 (row r0) and v01, v11 (row r1) at
/// weights fc along the row and fr across rows, in [0, 1].
inline double Bilinear(double v00, double v10, double v01, double v11, double fc, double fr) {
  const double top = v00 + fc * (v10 - v00);
  const double bottom = v01 + fc * (v11 - v01);
  return top + fr * (bottom - top);
}

[[noreturn]] void Outside(const std::string& path, double x, double y) {
  Fail(path, "does not cover the corridor: world point (" + FormatValue(x) + ", " + FormatValue(y) +
                 ") is outside the raster's cell centres");
}

/// A projected raster: node (i, j) reads the raster at origin + (x, y)
/// (converted to the CRS's linear unit), bilinearly between cell centres.
std::vector<double> SampleProjected(const Raster& raster, const HeightGrid& grid, const Eigen::Vector2d& origin,
                                    double horizontal_to_m, const GdalErrorCapture& gdal) {
  const double h = grid.resolution_m();
  auto world_x = [&](int i) { return grid.origin_xy_m().x() + i * h; };
  auto world_y = [&](int j) { return grid.origin_xy_m().y() + j * h; };
  constexpr double kSlack = 1e-9;
  const double* transform = raster.transform;
  // Continuous pixel coordinates, relative to pixel centres, of every node
  // column (x depends on i only) and row (y on j only).
  std::vector<double> pixel_column(static_cast<std::size_t>(grid.nx()));
  std::vector<double> pixel_row(static_cast<std::size_t>(grid.ny()));
  for (int i = 0; i < grid.nx(); ++i) {
    const double x = origin.x() + world_x(i) / horizontal_to_m;
    const double pc = (x - transform[0]) / transform[1] - 0.5;
    if (!(pc >= -kSlack && pc <= raster.columns - 1 + kSlack)) Outside(raster.path, world_x(i), world_y(0));
    pixel_column[static_cast<std::size_t>(i)] = pc;
  }
  for (int j = 0; j < grid.ny(); ++j) {
    const double y = origin.y() + world_y(j) / horizontal_to_m;
    const double pr = (y - transform[3]) / transform[5] - 0.5;
    if (!(pr >= -kSlack && pr <= raster.rows - 1 + kSlack)) Outside(raster.path, world_x(0), world_y(j));
    pixel_row[static_cast<std::size_t>(j)] = pr;
  }
  const auto [column_low, column_high] = std::minmax_element(pixel_column.begin(), pixel_column.end());
  const auto [row_low, row_high] = std::minmax_element(pixel_row.begin(), pixel_row.end());
  // Only the window under the corridor is read (a DEM may be far larger).
  const int window_column = LowerCentre(*column_low, raster.columns);
  const int window_row = LowerCentre(*row_low, raster.rows);
  const int window_columns =
      std::min(LowerCentre(*column_high, raster.columns) + 1, raster.columns - 1) - window_column + 1;
  const int window_rows = std::min(LowerCentre(*row_high, raster.rows) + 1, raster.rows - 1) - window_row + 1;
  const std::vector<double> values = ReadWindow(raster, window_column, window_row, window_columns, window_rows, gdal);
  RequireWindowData(raster, values, window_column, window_row, window_columns);
  auto value = [&](int c, int r) {
    return values[static_cast<std::size_t>(r - window_row) * static_cast<std::size_t>(window_columns) +
                  static_cast<std::size_t>(c - window_column)];
  };
  // Each node column's cell pair and weight, computed once.
  std::vector<int> cell_left(static_cast<std::size_t>(grid.nx()));
  std::vector<int> cell_right(cell_left.size());
  std::vector<double> column_weight(cell_left.size());
  for (std::size_t i = 0; i < cell_left.size(); ++i) {
    const double pc = pixel_column[i];
    cell_left[i] = LowerCentre(pc, raster.columns);
    cell_right[i] = std::min(cell_left[i] + 1, raster.columns - 1);
    column_weight[i] = std::clamp(pc - cell_left[i], 0.0, 1.0);
  }
  std::vector<double> sampled = HugePageVector<double>(grid.heights().size());
  const std::size_t nx = cell_left.size();
  // Rows are independent: the same values on any number of threads.
  ForEachRow(grid.ny(), [&](int j) {
    const double pr = pixel_row[static_cast<std::size_t>(j)];
    const int r0 = LowerCentre(pr, raster.rows);
    const int r1 = std::min(r0 + 1, raster.rows - 1);
    const double fr = std::clamp(pr - r0, 0.0, 1.0);
    double* row = sampled.data() + static_cast<std::size_t>(j) * nx;  // node (i, j), row-major
    for (std::size_t i = 0; i < nx; ++i) {
      const int c0 = cell_left[i];
      const int c1 = cell_right[i];
      const double fc = column_weight[i];
      row[i] = Bilinear(value(c0, r0), value(c1, r0), value(c0, r1), value(c1, r1), fc, fr);
    }
  });
  return sampled;
}

/// World +x over the raster: cos and sin of terrain.dem_rotation_deg.
struct Rotation {
  double cos = 1.0;
  double sin = 0.0;
  bool turned() const { return sin != 0.0 || cos != 1.0; }
};

/// A projected raster under a turned world frame: node (x, y) reads the
/// raster at origin + R (x, y). The grid's image is a parallelogram in the
/// raster, so it is read in column blocks whose windows stay small (a
/// diagonal corridor's bounding box in the raster may be far larger).
std::vector<double> SampleProjectedTurned(const Raster& raster, const HeightGrid& grid, const Eigen::Vector2d& origin,
                                          double horizontal_to_m, const Rotation& rotation,
                                          const GdalErrorCapture& gdal) {
  const double h = grid.resolution_m();
  const double* transform = raster.transform;
  // Continuous pixel coordinates of node (i, j), relative to cell centres.
  const auto pixel = [&](int i, int j) {
    const double x = grid.origin_xy_m().x() + i * h;
    const double y = grid.origin_xy_m().y() + j * h;
    const double cx = origin.x() + (rotation.cos * x - rotation.sin * y) / horizontal_to_m;
    const double cy = origin.y() + (rotation.sin * x + rotation.cos * y) / horizontal_to_m;
    return Eigen::Vector2d((cx - transform[0]) / transform[1] - 0.5, (cy - transform[3]) / transform[5] - 0.5);
  };
  constexpr double kSlack = 1e-9;
  const int last_i = grid.nx() - 1;
  const int last_j = grid.ny() - 1;
  for (const auto& [i, j] : {std::pair{0, 0}, std::pair{last_i, 0}, std::pair{0, last_j}, std::pair{last_i, last_j}}) {
    const Eigen::Vector2d p = pixel(i, j);
    if (!(p.x() >= -kSlack && p.x() <= raster.columns - 1 + kSlack && p.y() >= -kSlack &&
          p.y() <= raster.rows - 1 + kSlack)) {
      Outside(raster.path, grid.origin_xy_m().x() + i * h, grid.origin_xy_m().y() + j * h);
    }
  }
  struct Window {
    int column = 0;
    int row = 0;
    int columns = 0;
    int rows = 0;
  };
  // The cells under node columns [i0, i1]: the bilinear support of the
  // block's four corner nodes' bounding box.
  const auto window_of = [&](int i0, int i1) {
    Eigen::Vector2d low = pixel(i0, 0);
    Eigen::Vector2d high = low;
    for (const Eigen::Vector2d& p : {pixel(i1, 0), pixel(i0, last_j), pixel(i1, last_j)}) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    Window w;
    w.column = LowerCentre(low.x(), raster.columns);
    w.row = LowerCentre(low.y(), raster.rows);
    w.columns = std::min(LowerCentre(high.x(), raster.columns) + 1, raster.columns - 1) - w.column + 1;
    w.rows = std::min(LowerCentre(high.y(), raster.rows) + 1, raster.rows - 1) - w.row + 1;
    return w;
  };
  // Block width: halved until a block's window holds at most a sixteenth of
  // kMaxDemWindowCells (a single node column past that is refused by ReadWindow).
  int block = grid.nx();
  while (block > 1) {
    const Window w = window_of(0, block - 1);
    if (static_cast<std::size_t>(w.columns) * static_cast<std::size_t>(w.rows) <= kMaxDemWindowCells / 16) break;
    block = (block + 1) / 2;
  }
  std::vector<double> sampled = HugePageVector<double>(grid.heights().size());
  const auto nx = static_cast<std::size_t>(grid.nx());
  for (int i0 = 0; i0 < grid.nx(); i0 += block) {
    const int i1 = std::min(i0 + block, grid.nx()) - 1;
    const Window w = window_of(i0, i1);
    // GDAL caches every raster block a read touches until the dataset is
    // closed (whole rows of a striped file: a diagonal corridor would keep
    // most of the raster), so each of several blocks reads through a handle
    // of its own.
    std::unique_ptr<void, DatasetCloser> own;
    Raster source = raster;
    if (block < grid.nx()) {
      own.reset(GDALOpen(raster.path.c_str(), GA_ReadOnly));
      if (!own) Fail(raster.path, "could not be opened again" + gdal.Suffix());
      source.dataset = static_cast<GDALDatasetH>(own.get());
      source.band = GDALGetRasterBand(source.dataset, 1);
    }
    const std::vector<double> values = ReadWindow(source, w.column, w.row, w.columns, w.rows, gdal);
    own.reset();
    RequireWindowData(raster, values, w.column, w.row, w.columns);
    // A node's cells, kept inside the window against the last bit of rounding.
    const auto value = [&](int c, int r) {
      c = std::clamp(c, w.column, w.column + w.columns - 1);
      r = std::clamp(r, w.row, w.row + w.rows - 1);
      return values[static_cast<std::size_t>(r - w.row) * static_cast<std::size_t>(w.columns) +
                    static_cast<std::size_t>(c - w.column)];
    };
    ForEachRow(grid.ny(), [&](int j) {
      double* row = sampled.data() + static_cast<std::size_t>(j) * nx;
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d p = pixel(i, j);
        const int c0 = LowerCentre(p.x(), raster.columns);
        const int c1 = std::min(c0 + 1, raster.columns - 1);
        const double fc = std::clamp(p.x() - c0, 0.0, 1.0);
        const int r0 = LowerCentre(p.y(), raster.rows);
        const int r1 = std::min(r0 + 1, raster.rows - 1);
        const double fr = std::clamp(p.y() - r0, 0.0, 1.0);
        row[i] = Bilinear(value(c0, r0), value(c1, r0), value(c0, r1), value(c1, r1), fc, fr);
      }
    });
  }
  return sampled;
}

/// A geographic raster: warped (GDALReprojectImage, bilinear, the
/// transformation approximated within kDemWarpMaxErrorCells) onto the world
/// grid in the local transverse Mercator centred on the corridor origin
/// (longitude, latitude in the raster's own geographic CRS).
std::vector<double> SampleGeographic(const Raster& raster, OGRSpatialReferenceH raster_srs, const HeightGrid& grid,
                                     const Eigen::Vector2d& origin_lon_lat, const Rotation& rotation,
                                     std::string* local_crs, const GdalErrorCapture& gdal) {
  const double degrees_per_unit = OSRGetAngularUnits(raster_srs, nullptr) * 180.0 / std::numbers::pi;
  const double lon0 = origin_lon_lat.x() * degrees_per_unit;
  const double lat0 = origin_lon_lat.y() * degrees_per_unit;
  if (!(std::isfinite(lat0) && std::abs(lat0) < 90.0 && std::isfinite(lon0) && std::abs(lon0) <= 540.0)) {
    Fail(raster.path, "corridor origin (longitude " + FormatValue(lon0) + ", latitude " + FormatValue(lat0) +
                          ") is not a point on the globe; set terrain.dem_origin_lat_lon_deg or dem_origin_xy "
                          "(longitude, latitude in the raster's CRS)");
  }
  const Srs local(OSRNewSpatialReference(nullptr));
  auto* local_srs = static_cast<OGRSpatialReferenceH>(local.get());
  OSRSetAxisMappingStrategy(local_srs, OAMS_TRADITIONAL_GIS_ORDER);
  if (OSRSetProjCS(local_srs, "Ridgeline local transverse Mercator") != OGRERR_NONE ||
      OSRCopyGeogCSFrom(local_srs, raster_srs) != OGRERR_NONE ||
      OSRSetTM(local_srs, lat0, lon0, 1.0, 0.0, 0.0) != OGRERR_NONE ||
      OSRSetLinearUnits(local_srs, SRS_UL_METER, 1.0) != OGRERR_NONE) {
    Fail(raster.path, "cannot set up the local transverse Mercator projection for its geographic CRS" + gdal.Suffix());
  }
  char* proj = nullptr;
  if (OSRExportToProj4(local_srs, &proj) == OGRERR_NONE && proj != nullptr) *local_crs = proj;
  CPLFree(proj);
  const std::string local_wkt = ExportWkt(local_srs);

  // The destination: one pixel per world node, pixel centre on the node, north up.
  GDALDriverH memory = GDALGetDriverByName("MEM");
  if (memory == nullptr) Fail(raster.path, "GDAL's MEM driver is not available");
  const double h = grid.resolution_m();
  // The target's band is `heights` itself (MEM's DATAPOINTER), rows north first.
  std::vector<double> heights = HugePageVector(grid.heights().size(), std::numeric_limits<double>::quiet_NaN());
  const std::unique_ptr<void, DatasetCloser> target(
      GDALCreate(memory, "", grid.nx(), grid.ny(), 0, GDT_Float64, nullptr));
  if (!target) Fail(raster.path, "cannot create the warp target" + gdal.Suffix());
  auto* target_dataset = static_cast<GDALDatasetH>(target.get());
  char pointer[64];
  std::snprintf(pointer, sizeof pointer, "DATAPOINTER=%p", static_cast<void*>(heights.data()));
  char* band_options[] = {pointer, nullptr};
  if (GDALAddBand(target_dataset, GDT_Float64, band_options) != CE_None) {
    Fail(raster.path, "cannot create the warp target" + gdal.Suffix());
  }
  double target_transform[6] = {grid.origin_xy_m().x() - 0.5 * h, h, 0.0, grid.max_xy_m().y() + 0.5 * h, 0.0, -h};
  if (rotation.turned()) {
    // Pixel (P, L) is world (x0 + P h, y1 - L h) (corner-based), at R (x, y)
    // in the local transverse Mercator.
    const double x0 = target_transform[0];
    const double y1 = target_transform[3];
    const double c = rotation.cos;
    const double s = rotation.sin;
    const double turned[6] = {c * x0 - s * y1, c * h, s * h, s * x0 + c * y1, s * h, -c * h};
    std::copy(std::begin(turned), std::end(turned), std::begin(target_transform));
  }
  GDALSetGeoTransform(target_dataset, target_transform);
  GDALSetProjection(target_dataset, local_wkt.c_str());
  GDALRasterBandH target_band = GDALGetRasterBand(target_dataset, 1);
  GDALSetRasterNoDataValue(target_band, std::numeric_limits<double>::quiet_NaN());

  // Coverage and no-data, before warping: the grid's boundary nodes in raster
  // pixel coordinates must lie within the cell centres, and the cells under
  // their bounding box (which holds every node's support) must all be valid.
  void* transformer = GDALCreateGenImgProjTransformer2(raster.dataset, target_dataset, nullptr);
  if (transformer == nullptr) {
    Fail(raster.path, "GDAL cannot transform between its CRS and the local transverse Mercator" + gdal.Suffix());
  }
  std::vector<std::pair<int, int>> boundary;
  for (int i = 0; i < grid.nx(); ++i) boundary.insert(boundary.end(), {{i, 0}, {i, grid.ny() - 1}});
  for (int j = 1; j + 1 < grid.ny(); ++j) boundary.insert(boundary.end(), {{0, j}, {grid.nx() - 1, j}});
  std::vector<double> px(boundary.size());
  std::vector<double> py(boundary.size());
  std::vector<double> pz(boundary.size(), 0.0);
  std::vector<int> ok(boundary.size(), 0);
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    px[k] = boundary[k].first + 0.5;
    py[k] = (grid.ny() - 1 - boundary[k].second) + 0.5;
  }
  GDALGenImgProjTransform(transformer, TRUE, static_cast<int>(boundary.size()), px.data(), py.data(), pz.data(),
                          ok.data());
  GDALDestroyGenImgProjTransformer(transformer);
  constexpr double kSlack = 1e-7;
  double column_low = std::numeric_limits<double>::infinity();
  double column_high = -column_low;
  double row_low = column_low;
  double row_high = -column_low;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const double pc = px[k] - 0.5;  // relative to cell centres
    const double pr = py[k] - 0.5;
    if (ok[k] == 0 ||
        !(pc >= -kSlack && pc <= raster.columns - 1 + kSlack && pr >= -kSlack && pr <= raster.rows - 1 + kSlack)) {
      Outside(raster.path, grid.origin_xy_m().x() + boundary[k].first * h,
              grid.origin_xy_m().y() + boundary[k].second * h);
    }
    column_low = std::min(column_low, pc);
    column_high = std::max(column_high, pc);
    row_low = std::min(row_low, pr);
    row_high = std::max(row_high, pr);
  }
  const int window_column = LowerCentre(column_low, raster.columns);
  const int window_row = LowerCentre(row_low, raster.rows);
  const int window_columns =
      std::min(LowerCentre(column_high, raster.columns) + 1, raster.columns - 1) - window_column + 1;
  const std::vector<double> window =
      ReadWindow(raster, window_column, window_row, window_columns,
                 std::min(LowerCentre(row_high, raster.rows) + 1, raster.rows - 1) - window_row + 1, gdal);
  RequireWindowData(raster, window, window_column, window_row, window_columns);

  // XSCALE = YSCALE = 1: plain bilinear between the four nearest cell
  // centres, as for a projected raster; by default GDAL widens the kernel to
  // an average where the world grid is coarser than the raster.
  GDALWarpOptions* options = GDALCreateWarpOptions();
  options->papszWarpOptions = CSLSetNameValue(options->papszWarpOptions, "XSCALE", "1");
  options->papszWarpOptions = CSLSetNameValue(options->papszWarpOptions, "YSCALE", "1");
  // A node the warp cannot compute is no-data (NaN); the target is not
  // read back first.
  options->papszWarpOptions = CSLSetNameValue(options->papszWarpOptions, "INIT_DEST", "NO_DATA");
  // Each target row is transformed and interpolated on its own: the same
  // values on any number of threads. Along a row the approximate
  // transformer interpolates linearly between exactly transformed nodes,
  // halving each run until its midpoint is within the error.
  options->papszWarpOptions =
      CSLSetNameValue(options->papszWarpOptions, "NUM_THREADS", std::to_string(BuildThreads()).c_str());
  const CPLErr warped =
      GDALReprojectImage(raster.dataset, GDALGetProjectionRef(raster.dataset), target_dataset, local_wkt.c_str(),
                         GRA_Bilinear, 0.0, kDemWarpMaxErrorCells, nullptr, nullptr, options);
  GDALDestroyWarpOptions(options);
  if (warped != CE_None) Fail(raster.path, "reprojection to the local transverse Mercator failed" + gdal.Suffix());
  GDALFlushCache(target_dataset);
  // North-first rows to the grid's south-first order, in place.
  const auto nx = static_cast<std::size_t>(grid.nx());
  for (std::size_t low = 0, high = static_cast<std::size_t>(grid.ny()) - 1; low < high; ++low, --high) {
    std::swap_ranges(heights.begin() + static_cast<std::ptrdiff_t>(low * nx),
                     heights.begin() + static_cast<std::ptrdiff_t>((low + 1) * nx),
                     heights.begin() + static_cast<std::ptrdiff_t>(high * nx));
  }
  for (int j = 0; j < grid.ny(); ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      if (!std::isfinite(heights[static_cast<std::size_t>(j) * nx + i]))
        Outside(raster.path, grid.origin_xy_m().x() + static_cast<double>(i) * h, grid.origin_xy_m().y() + j * h);
    }
  }
  return heights;
}

/// A file modified less than this long before it is read may be modified
/// again within the file system's timestamp granularity without its
/// identity changing (the same size, the same modification time): its
/// layer is not kept [s].
constexpr double kSettledAfterS = 2.0;

/// The identity of the files a DEM layer is read from.
struct LayerFiles {
  std::string key;       ///< Every file's path, device, inode, size, modification time; "" if one cannot be read.
  bool settled = false;  ///< Every file last modified at least kSettledAfterS ago.
};

/// Everything a DEM layer's heights depend on: the identity of every file
/// of the dataset (GDALGetFileList: the raster, its sidecars, a VRT's
/// sources), the terrain's DEM fields and the grid's nodes. The key is ""
/// when a file's identity cannot be read (then the layer is not kept).
LayerFiles DemLayerKey(GDALDatasetH dataset, const TerrainSpec& terrain, const HeightGrid& grid) {
  LayerFiles layer;
  layer.settled = true;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  std::string& key = layer.key;
  char** files = GDALGetFileList(dataset);
  for (char** file = files; file != nullptr && *file != nullptr; ++file) {
    struct stat status {};
    if (::stat(*file, &status) != 0) {
      CSLDestroy(files);
      return {};
    }
    const double age_s = static_cast<double>(now.tv_sec - status.st_mtim.tv_sec) +
                         1e-9 * static_cast<double>(now.tv_nsec - status.st_mtim.tv_nsec);
    if (!(age_s >= kSettledAfterS)) layer.settled = false;
    key += std::string(*file) + "\n" + std::to_string(status.st_dev) + ":" + std::to_string(status.st_ino) + ":" +
           std::to_string(status.st_size) + ":" + std::to_string(status.st_mtim.tv_sec) + "." +
           std::to_string(status.st_mtim.tv_nsec) + "\n";
  }
  CSLDestroy(files);
  if (key.empty()) return {};
  char number[32];
  const auto add = [&key, &number](double value) {
    std::snprintf(number, sizeof number, "%a ", value);
    key += number;
  };
  for (const double v :
       {terrain.dem_origin_xy.x(), terrain.dem_origin_xy.y(), terrain.dem_rotation_deg, terrain.dem_vertical_scale,
        terrain.dem_vertical_offset_m, terrain.dem_subtract_minimum ? 1.0 : 0.0, grid.origin_xy_m().x(),
        grid.origin_xy_m().y(), grid.resolution_m(), static_cast<double>(grid.nx()), static_cast<double>(grid.ny())}) {
    add(v);
  }
  key += "|";
  for (const double v : terrain.dem_origin_lat_lon_deg) add(v);
  return layer;
}

/// The geographic DEM layer last sampled in this process (its heights in
/// metres and the minimum subtracted from them, for the next build of the
/// same key) and the process's counts, under one mutex.
struct KeptLayer {
  std::mutex mutex;
  std::string key;
  std::shared_ptr<const std::vector<double>> metres;
  double shift = 0.0;
  DemSampling sampling;
  DemLayerCounts counts;
};

KeptLayer& Kept() {
  static KeptLayer kept;
  return kept;
}

/// Adds `metres - shift` (one value a node, row-major) to `grid`.
void AddToGrid(const std::vector<double>& metres, double shift, HeightGrid* grid) {
  const auto nx = static_cast<std::size_t>(grid->nx());
  ForEachRow(grid->ny(), [&](int j) {
    const double* row = metres.data() + static_cast<std::size_t>(j) * nx;
    for (std::size_t i = 0; i < nx; ++i) grid->Node(static_cast<int>(i), j) += row[i] - shift;
  });
}

}  // namespace

DemSampling AddDemLayer(const TerrainSpec& terrain, HeightGrid* grid) {
  const std::string& path = terrain.dem_file;
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  if (!std::filesystem::exists(path)) Fail(path, "no such file");
  CheckAsciiGrid(path);
  const GdalErrorCapture gdal;
  Raster raster;
  raster.path = path;
  raster.dataset = GDALOpen(path.c_str(), GA_ReadOnly);
  if (raster.dataset == nullptr) {
    Fail(path, "not a raster GDAL can read (GeoTIFF, ESRI ASCII grid, DTED, SRTM HGT, ...)" + gdal.Suffix());
  }
  const std::unique_ptr<void, DatasetCloser> dataset(raster.dataset);
  const LayerFiles layer = DemLayerKey(raster.dataset, terrain, *grid);
  const std::string& key = layer.key;
  if (!key.empty()) {
    std::shared_ptr<const std::vector<double>> metres;
    double shift = 0.0;
    DemSampling sampling;
    {
      KeptLayer& kept = Kept();
      const std::lock_guard<std::mutex> lock(kept.mutex);
      if (kept.key == key) {
        metres = kept.metres;
        shift = kept.shift;
        sampling = kept.sampling;
        ++kept.counts.reused;
      }
    }
    if (metres) {
      AddToGrid(*metres, shift, grid);
      return sampling;
    }
  }
  if (GDALGetRasterCount(raster.dataset) < 1) Fail(path, "has no raster band");
  double* transform = raster.transform;
  if (GDALGetGeoTransform(raster.dataset, transform) != CE_None) Fail(path, "has no georeferencing (geotransform)");
  if (transform[2] != 0.0 || transform[4] != 0.0) Fail(path, "is rotated; only north-up rasters are supported");
  if (!std::all_of(transform, transform + 6, [](double v) { return std::isfinite(v); }) || transform[1] <= 0.0 ||
      transform[5] == 0.0) {
    Fail(path, "has a degenerate geotransform (pixel size zero, negative width or not finite)");
  }
  raster.band = GDALGetRasterBand(raster.dataset, 1);
  raster.columns = GDALGetRasterXSize(raster.dataset);
  raster.rows = GDALGetRasterYSize(raster.dataset);
  raster.nodata = GDALGetRasterNoDataValue(raster.band, &raster.has_nodata);
  if (raster.columns < 1 || raster.rows < 1) Fail(path, "has an empty raster");

  // Horizontal reference: a projected CRS in metres (or another length unit,
  // converted); a geographic CRS (degrees) is reprojected onto the world grid.
  const char* wkt = GDALGetProjectionRef(raster.dataset);
  const Srs srs = (wkt != nullptr && wkt[0] != '\0') ? MakeSrs(wkt) : Srs();
  auto* raster_srs = static_cast<OGRSpatialReferenceH>(srs.get());
  const bool geographic = raster_srs != nullptr && OSRIsGeographic(raster_srs) != 0;
  double horizontal_to_m = 1.0;
  if (raster_srs != nullptr && !geographic && OSRIsProjected(raster_srs))
    horizontal_to_m = OSRGetLinearUnits(raster_srs, nullptr);
  if (!std::isfinite(horizontal_to_m) || horizontal_to_m <= 0.0)
    Fail(path, "has a CRS whose linear unit is not a positive length");

  // The corridor origin (world x/y = 0) in the raster's coordinates.
  Eigen::Vector2d origin = terrain.dem_origin_xy;
  if (!terrain.dem_origin_lat_lon_deg.empty()) {
    if (raster_srs == nullptr) {
      Fail(path,
           "has no CRS, so terrain.dem_origin_lat_lon_deg cannot be placed on it; give terrain.dem_origin_xy "
           "in the raster's coordinates instead");
    }
    const Srs wgs84(OSRNewSpatialReference(nullptr));
    auto* wgs84_srs = static_cast<OGRSpatialReferenceH>(wgs84.get());
    OSRImportFromEPSG(wgs84_srs, 4326);
    OSRSetAxisMappingStrategy(wgs84_srs, OAMS_TRADITIONAL_GIS_ORDER);
    OGRCoordinateTransformationH to_raster = OCTNewCoordinateTransformation(wgs84_srs, raster_srs);
    double x = terrain.dem_origin_lat_lon_deg[1];
    double y = terrain.dem_origin_lat_lon_deg[0];
    const bool moved = to_raster != nullptr && OCTTransform(to_raster, 1, &x, &y, nullptr) != 0;
    if (to_raster != nullptr) OCTDestroyCoordinateTransformation(to_raster);
    if (!moved || !std::isfinite(x) || !std::isfinite(y)) {
      Fail(path, "cannot transform terrain.dem_origin_lat_lon_deg (WGS 84) into the raster's CRS" + gdal.Suffix());
    }
    origin = Eigen::Vector2d(x, y);
  }

  GDALRasterBandH band = raster.band;
  double vertical_to_m = 1.0;
  const std::string unit = GDALGetRasterUnitType(band);
  if (unit == "ft" || unit == "foot" || unit == "feet") vertical_to_m = 0.3048;
  if (unit == "US survey foot") vertical_to_m = 1200.0 / 3937.0;

  DemSampling sampling;
  if (grid->nx() < 1 || grid->ny() < 1) return sampling;
  sampling.reprojected = geographic;
  sampling.origin_in_raster_crs = origin;
  // The sampled DEM values, converted to metres in place.
  Rotation rotation;
  if (terrain.dem_rotation_deg != 0.0) {
    const double angle = terrain.dem_rotation_deg * std::numbers::pi / 180.0;
    rotation = Rotation{std::cos(angle), std::sin(angle)};
  }
  std::vector<double> metres =
      geographic          ? SampleGeographic(raster, raster_srs, *grid, origin, rotation, &sampling.local_crs, gdal)
      : rotation.turned() ? SampleProjectedTurned(raster, *grid, origin, horizontal_to_m, rotation, gdal)
                          : SampleProjected(raster, *grid, origin, horizontal_to_m, gdal);
  // Per row: scaled to metres in place, its first non-finite node, its lowest.
  const auto nx = static_cast<std::size_t>(grid->nx());
  const auto ny = static_cast<std::size_t>(grid->ny());
  std::vector<std::size_t> first_bad(ny, nx);
  std::vector<double> row_lowest(ny, std::numeric_limits<double>::infinity());
  ForEachRow(grid->ny(), [&](int j) {
    double* row = metres.data() + static_cast<std::size_t>(j) * nx;
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < nx; ++i) {
      row[i] = row[i] * vertical_to_m * terrain.dem_vertical_scale + terrain.dem_vertical_offset_m;
      if (!std::isfinite(row[i]) && first_bad[static_cast<std::size_t>(j)] == nx)
        first_bad[static_cast<std::size_t>(j)] = i;
      lowest = std::min(lowest, row[i]);
    }
    row_lowest[static_cast<std::size_t>(j)] = lowest;
  });
  const double h = grid->resolution_m();
  for (std::size_t j = 0; j < ny; ++j) {
    if (first_bad[j] == nx) continue;
    Fail(path, "height at world point (" +
                   FormatValue(grid->origin_xy_m().x() + static_cast<double>(first_bad[j]) * h) + ", " +
                   FormatValue(grid->origin_xy_m().y() + static_cast<double>(j) * h) + ") is not finite after scaling");
  }
  const double shift = terrain.dem_subtract_minimum ? *std::min_element(row_lowest.begin(), row_lowest.end()) : 0.0;
  AddToGrid(metres, shift, grid);
  KeptLayer& kept = Kept();
  const std::lock_guard<std::mutex> lock(kept.mutex);
  ++kept.counts.sampled;
  if (!key.empty() && layer.settled && sampling.reprojected &&
      metres.size() * sizeof(double) <= kMaxKeptDemLayerBytes) {
    kept.key = key;
    kept.metres = std::make_shared<const std::vector<double>>(std::move(metres));
    kept.shift = shift;
    kept.sampling = sampling;
  }
  return sampling;
}

DemLayerCounts CountDemLayers() {
  KeptLayer& kept = Kept();
  const std::lock_guard<std::mutex> lock(kept.mutex);
  return kept.counts;
}

}  // namespace ridgeline::world
