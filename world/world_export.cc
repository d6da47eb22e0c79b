#include "world/world_export.h"

#include <octomap/OcTree.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace ridgeline::world {
namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

/// Writes rows (top row first) of `width` x `height` pixels with libpng.
void WritePng(const std::string& path, int width, int height, int bit_depth, int color_type,
              const std::vector<std::vector<unsigned char>>& rows) {
  const std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot write " + path + ": libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot write " + path + ": libpng error");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (const auto& row : rows) png_write_row(png, row.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

}  // namespace

std::vector<double> SampleSurface(const WorldGeometry& world) {
  const HeightGrid& grid = world.terrain;
  std::vector<double> surface(grid.heights().size());
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      surface[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx()) + static_cast<std::size_t>(i)] =
          world.SurfaceHeightAt(grid.origin_xy_m().x() + i * grid.resolution_m(),
                                grid.origin_xy_m().y() + j * grid.resolution_m());
    }
  }
  return surface;
}

void WriteShadedReliefPng(const WorldGeometry& world, const std::string& path) {
  const HeightGrid& grid = world.terrain;
  const std::vector<double> surface = SampleSurface(world);
  const int nx = grid.nx();
  const int ny = grid.ny();
  auto at = [&](int i, int j) {
    i = std::clamp(i, 0, nx - 1);
    j = std::clamp(j, 0, ny - 1);
    return surface[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)];
  };
  const auto [low_it, high_it] = std::minmax_element(surface.begin(), surface.end());
  const double low = *low_it;
  const double span = std::max(*high_it - low, 1e-9);
  const Eigen::Vector3d light = Eigen::Vector3d(-1.0, 1.0, std::sqrt(2.0)).normalized();
  std::vector<std::vector<unsigned char>> rows(static_cast<std::size_t>(ny));
  for (int row = 0; row < ny; ++row) {
    const int j = ny - 1 - row;  // north up
    auto& pixels = rows[static_cast<std::size_t>(row)];
    pixels.resize(static_cast<std::size_t>(nx) * 3);
    for (int i = 0; i < nx; ++i) {
      const double h = grid.resolution_m();
      const Eigen::Vector3d normal =
          Eigen::Vector3d(-(at(i + 1, j) - at(i - 1, j)) / (2.0 * h), -(at(i, j + 1) - at(i, j - 1)) / (2.0 * h), 1.0)
              .normalized();
      const double shade = 0.25 + 0.75 * std::max(0.0, normal.dot(light));
      const double fraction = (at(i, j) - low) / span;
      const Eigen::Vector3d color =
          Eigen::Vector3d(70, 140, 60) * (1.0 - fraction) + Eigen::Vector3d(150, 110, 70) * fraction;
      for (int c = 0; c < 3; ++c) {
        pixels[static_cast<std::size_t>(i) * 3 + static_cast<std::size_t>(c)] =
            static_cast<unsigned char>(std::clamp(color[c] * shade * 1.4, 0.0, 255.0));
      }
    }
  }
  WritePng(path, nx, ny, 8, PNG_COLOR_TYPE_RGB, rows);
}

void WriteHeightmapPng(const WorldGeometry& world, const std::string& path, double* min_height_m,
                       double* max_height_m) {
  const HeightGrid& grid = world.terrain;
  const std::vector<double> surface = SampleSurface(world);
  const auto [low_it, high_it] = std::minmax_element(surface.begin(), surface.end());
  *min_height_m = *low_it;
  *max_height_m = *high_it;
  const double span = std::max(*high_it - *low_it, 1e-12);
  std::vector<std::vector<unsigned char>> rows(static_cast<std::size_t>(grid.ny()));
  for (int row = 0; row < grid.ny(); ++row) {
    const int j = grid.ny() - 1 - row;
    auto& pixels = rows[static_cast<std::size_t>(row)];
    pixels.resize(static_cast<std::size_t>(grid.nx()) * 2);
    for (int i = 0; i < grid.nx(); ++i) {
      const double z =
          surface[static_cast<std::size_t>(j) * static_cast<std::size_t>(grid.nx()) + static_cast<std::size_t>(i)];
      const auto value = static_cast<std::uint16_t>(std::lround((z - *low_it) / span * 65535.0));
      pixels[static_cast<std::size_t>(i) * 2] = static_cast<unsigned char>(value >> 8);  // PNG is big-endian
      pixels[static_cast<std::size_t>(i) * 2 + 1] = static_cast<unsigned char>(value & 0xFF);
    }
  }
  WritePng(path, grid.nx(), grid.ny(), 16, PNG_COLOR_TYPE_GRAY, rows);
}

void WriteMeshPly(const WorldGeometry& world, const std::string& path) {
  const HeightGrid& grid = world.terrain;
  std::vector<float> vertices;
  std::vector<std::uint32_t> faces;
  auto vertex = [&](double x, double y, double z) {
    vertices.push_back(static_cast<float>(x));
    vertices.push_back(static_cast<float>(y));
    vertices.push_back(static_cast<float>(z));
    return static_cast<std::uint32_t>(vertices.size() / 3 - 1);
  };
  auto face = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    faces.push_back(a);
    faces.push_back(b);
    faces.push_back(c);
  };
  for (int j = 0; j < grid.ny(); ++j) {
    for (int i = 0; i < grid.nx(); ++i) {
      vertex(grid.origin_xy_m().x() + i * grid.resolution_m(), grid.origin_xy_m().y() + j * grid.resolution_m(),
             grid.Node(i, j));
    }
  }
  auto index = [&](int i, int j) { return static_cast<std::uint32_t>(j * grid.nx() + i); };
  for (int j = 0; j + 1 < grid.ny(); ++j) {
    for (int i = 0; i + 1 < grid.nx(); ++i) {
      face(index(i, j), index(i + 1, j), index(i, j + 1));
      face(index(i + 1, j), index(i + 1, j + 1), index(i, j + 1));
    }
  }
  for (const Prism& prism : world.obstacles) {
    const auto n = static_cast<std::uint32_t>(prism.polygon_xy_m.size());
    const std::uint32_t first = static_cast<std::uint32_t>(vertices.size() / 3);
    for (const auto& p : prism.polygon_xy_m) vertex(p.x(), p.y(), prism.base_z_m);
    for (const auto& p : prism.polygon_xy_m) vertex(p.x(), p.y(), prism.top_z_m);
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t next = (k + 1) % n;
      face(first + k, first + next, first + n + next);
      face(first + k, first + n + next, first + n + k);
    }
    for (std::uint32_t k = 1; k + 1 < n; ++k) face(first + n, first + n + k, first + n + k + 1);
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  out << "ply\nformat binary_little_endian 1.0\ncomment Ridgeline world, ENU metres\nelement vertex "
      << vertices.size() / 3 << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
      << faces.size() / 3 << "\nproperty list uchar uint vertex_indices\nend_header\n";
  // The PLY header declares binary_little_endian floats: the bytes are written as they are in memory.
  // cppcheck-suppress invalidPointerCast
  out.write(reinterpret_cast<const char*>(vertices.data()),
            static_cast<std::streamsize>(vertices.size() * sizeof(float)));
  for (std::size_t f = 0; f < faces.size(); f += 3) {
    const unsigned char three = 3;
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(&faces[f]), 3 * sizeof(std::uint32_t));
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

void WriteOctomapBt(const OccupancyMap& map, const std::string& path) {
  if (!map.tree().writeBinaryConst(path)) throw std::runtime_error("cannot write " + path);
}

}  // namespace ridgeline::world
