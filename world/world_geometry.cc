#include "world/world_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <utility>

#include "core/content_hash.h"
#include "core/huge_pages.h"
#include "core/random_stream.h"
#include "world/dem_raster.h"
#include "world/octomap_terrain.h"

namespace ridgeline::world {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// 16 unit gradients evenly spaced on the circle.
const std::array<Eigen::Vector2d, 16>& Gradients() {
  static const std::array<Eigen::Vector2d, 16> gradients = [] {
    std::array<Eigen::Vector2d, 16> g;
    for (int k = 0; k < 16; ++k) {
      const double angle = 2.0 * std::numbers::pi * (k + 0.5) / 16.0;
      g[static_cast<std::size_t>(k)] = Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    return g;
  }();
  return gradients;
}

double Fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

/// std::floor(t) for |t| < 2^63, without a library call: the truncation,
/// less one when it lies above t; an integral t (either zero) is its own floor.
double LatticeFloor(double t) {
  const auto truncated = static_cast<double>(static_cast<std::int64_t>(t));
  if (truncated == t) return t;
  return truncated > t ? truncated - 1.0 : truncated;
}

/// The gradient of lattice point (cx, cy) under the seed's `base`: a
/// multiply-xorshift mix of (cx, cy, seed).
const Eigen::Vector2d& LatticeGradient(std::uint32_t base, std::uint32_t cx, std::uint32_t cy) {
  std::uint32_t hash = base ^ (cx * 0x9E3779B1U) ^ (cy * 0x85EBCA77U);
  hash ^= hash >> 15;
  hash *= 0x2C1B3C6DU;
  hash ^= hash >> 12;
  hash *= 0x297A2D39U;
  hash ^= hash >> 15;
  return Gradients()[hash & 15U];
}

/// Adds one octave of gradient noise n(x_i f, y f) (GradientNoise, the same
/// operations) to row[i] for the row's nodes x_i = x0 + (first + i) h: amplitude n
/// (fBm) or amplitude (1 - |n|)^2 (ridged). Along a row the y terms are
/// computed once and each lattice cell's gradients once per cell; the nodes
/// of one cell form a loop without branches, which the compiler vectorises.
template <bool kRidged>
void AddNoiseOctaveToRow(double x0, int first_node, double h, double y, double frequency, double amplitude,
                         std::uint64_t seed, std::span<double> row) {
  const auto base = static_cast<std::uint32_t>(Mix64(seed));
  const double ty = y * frequency;
  const double fy = LatticeFloor(ty);
  const auto iy = static_cast<std::uint32_t>(static_cast<std::int64_t>(fy));
  const double dy = ty - fy;
  const double v = Fade(dy);
  const int nodes = static_cast<int>(row.size());
  double* const out = row.data();
  const auto lattice_x = [&](int i) { return (x0 + static_cast<double>(first_node + i) * h) * frequency; };
  for (int first = 0; first < nodes;) {
    const double fx = LatticeFloor(lattice_x(first));
    // The cell's last node from the boundary x = (fx + 1) / f, corrected against
    // LatticeFloor itself (lattice_x is non-decreasing in i, so a cell's nodes
    // are contiguous).
    const double boundary = std::ceil(((fx + 1.0) / frequency - x0) / h) - first_node;
    int end = boundary >= static_cast<double>(nodes) ? nodes : std::max(first + 1, static_cast<int>(boundary));
    while (end > first + 1 && LatticeFloor(lattice_x(end - 1)) != fx) --end;
    while (end < nodes && LatticeFloor(lattice_x(end)) == fx) ++end;
    const auto ix = static_cast<std::uint32_t>(static_cast<std::int64_t>(fx));
    const Eigen::Vector2d& g00 = LatticeGradient(base, ix, iy);
    const Eigen::Vector2d& g10 = LatticeGradient(base, ix + 1U, iy);
    const Eigen::Vector2d& g01 = LatticeGradient(base, ix, iy + 1U);
    const Eigen::Vector2d& g11 = LatticeGradient(base, ix + 1U, iy + 1U);
    const double x00 = g00.x();
    const double x10 = g10.x();
    const double x01 = g01.x();
    const double x11 = g11.x();
    const double y00 = g00.y() * dy;
    const double y10 = g10.y() * dy;
    const double y01 = g01.y() * (dy - 1.0);
    const double y11 = g11.y() * (dy - 1.0);
    for (int i = first; i < end; ++i) {
      const double dx = lattice_x(i) - fx;
      const double n00 = x00 * dx + y00;
      const double n10 = x10 * (dx - 1.0) + y10;
      const double n01 = x01 * dx + y01;
      const double n11 = x11 * (dx - 1.0) + y11;
      const double u = Fade(dx);
      const double bottom = n00 + u * (n10 - n00);
      const double top = n01 + u * (n11 - n01);
      const double n = std::numbers::sqrt2 * (bottom + v * (top - bottom));
      if constexpr (kRidged) {
        const double ridge = 1.0 - std::abs(n);
        out[i] += amplitude * ridge * ridge;
      } else {
        out[i] += amplitude * n;
      }
    }
    first = end;
  }
}

Eigen::Vector2d Direction(double degrees) { return {std::cos(degrees * kDegToRad), std::sin(degrees * kDegToRad)}; }

/// Piecewise-linear 0 -> 1 over [-width/2, width/2]; a unit step at 0 when width is 0.
double Ramp(double s, double width) {
  if (width <= 0.0) return s >= 0.0 ? 1.0 : 0.0;
  return std::clamp(s / width + 0.5, 0.0, 1.0);
}

/// Footprint of a box of edges (sx, sy) centred at c, rotated by yaw, CCW.
std::vector<Eigen::Vector2d> RectangleFootprint(const Eigen::Vector2d& center, double size_x, double size_y,
                                                double yaw_rad) {
  const Eigen::Vector2d ax(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const double hx = 0.5 * size_x;
  const double hy = 0.5 * size_y;
  if (yaw_rad == 0.0) {  // exact corners for axis-aligned boxes
    return {{center.x() - hx, center.y() - hy},
            {center.x() + hx, center.y() - hy},
            {center.x() + hx, center.y() + hy},
            {center.x() - hx, center.y() + hy}};
  }
  return {center - hx * ax - hy * ay, center + hx * ax - hy * ay, center + hx * ax + hy * ay,
          center - hx * ax + hy * ay};
}

std::vector<Eigen::Vector2d> CircleFootprint(const Eigen::Vector2d& center, double radius, int sides) {
  std::vector<Eigen::Vector2d> polygon;
  polygon.reserve(static_cast<std::size_t>(sides));
  for (int k = 0; k < sides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / sides;
    polygon.emplace_back(center.x() + radius * std::cos(angle), center.y() + radius * std::sin(angle));
  }
  return polygon;
}

/// Lowest terrain height under the polygon: at its vertices, along its edges
/// every quarter grid cell, and at the grid nodes inside it.
double LowestUnder(const HeightGrid& grid, const Prism& prism) {
  double lowest = std::numeric_limits<double>::infinity();
  const auto& polygon = prism.polygon_xy_m;
  const double step = 0.25 * grid.resolution_m();
  Eigen::Vector2d low = polygon.front();
  Eigen::Vector2d high = polygon.front();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[(k + 1) % polygon.size()];
    low = low.cwiseMin(a);
    high = high.cwiseMax(a);
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int s = 0; s <= samples; ++s) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / samples);
      lowest = std::min(lowest, grid.HeightAt(p.x(), p.y()));
    }
  }
  const double h = grid.resolution_m();
  const Eigen::Vector2d& origin = grid.origin_xy_m();
  const int i0 = std::max(0, static_cast<int>(std::ceil((low.x() - origin.x()) / h)));
  const int i1 = std::min(grid.nx() - 1, static_cast<int>(std::floor((high.x() - origin.x()) / h)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((low.y() - origin.y()) / h)));
  const int j1 = std::min(grid.ny() - 1, static_cast<int>(std::floor((high.y() - origin.y()) / h)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      if (prism.Contains(origin.x() + i * h, origin.y() + j * h)) lowest = std::min(lowest, grid.Node(i, j));
    }
  }
  return lowest;
}

Prism MakePrism(ObstacleKind kind, std::vector<Eigen::Vector2d> polygon, double height, const HeightGrid& grid) {
  Prism prism;
  prism.kind = kind;
  prism.polygon_xy_m = std::move(polygon);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& p : prism.polygon_xy_m) sum += p;
  prism.center_xy_m = sum / static_cast<double>(prism.polygon_xy_m.size());
  for (const auto& p : prism.polygon_xy_m) {
    prism.bounding_radius_m = std::max(prism.bounding_radius_m, (p - prism.center_xy_m).norm());
  }
  prism.base_z_m = LowestUnder(grid, prism);
  prism.top_z_m = prism.base_z_m + height;
  return prism;
}

/// Adds the noise layers of `terrain` (fBm, then ridged; octaves in order) to
/// the row of nodes x_i = x0 + (first + i) h at y.
void AddNoiseLayersToRow(const TerrainSpec& terrain, const std::vector<std::uint64_t>& fbm_seeds,
                         const std::vector<std::uint64_t>& ridged_seeds, double x0, int first_node, double h, double y,
                         std::span<double> row) {
  for (std::size_t l = 0; l < terrain.fbm.size(); ++l) {
    const NoiseLayer& layer = terrain.fbm[l];
    double frequency = 1.0 / layer.base_wavelength_m;
    double amplitude = layer.amplitude_m;
    for (int o = 0; o < layer.octaves; ++o) {
      AddNoiseOctaveToRow<false>(x0, first_node, h, y, frequency, amplitude,
                                 fbm_seeds[l] + static_cast<std::uint64_t>(o), row);
      frequency *= layer.lacunarity;
      amplitude *= layer.persistence;
    }
  }
  for (std::size_t l = 0; l < terrain.ridged.size(); ++l) {
    const NoiseLayer& layer = terrain.ridged[l];
    double frequency = 1.0 / layer.base_wavelength_m;
    double amplitude = layer.amplitude_m;
    for (int o = 0; o < layer.octaves; ++o) {
      AddNoiseOctaveToRow<true>(x0, first_node, h, y, frequency, amplitude,
                                ridged_seeds[l] + static_cast<std::uint64_t>(o), row);
      frequency *= layer.lacunarity;
      amplitude *= layer.persistence;
    }
  }
}

/// `height` (the noise layers' sum at (x, y)) plus the shape layers:
/// sinusoids, slopes, steps, ditches.
double AddShapeLayers(const TerrainSpec& terrain, double height, double x, double y) {
  for (const SinusoidLayer& layer : terrain.sinusoids) {
    const double s = Eigen::Vector2d(x, y).dot(Direction(layer.direction_deg));
    height +=
        layer.amplitude_m * std::sin(2.0 * std::numbers::pi * s / layer.wavelength_m + layer.phase_deg * kDegToRad);
  }
  for (const SlopeLayer& layer : terrain.slopes) {
    const double s = (Eigen::Vector2d(x, y) - layer.origin_xy_m).dot(Direction(layer.direction_deg));
    height += layer.grade * std::clamp(s, layer.extent_m[0], layer.extent_m[1]);
  }
  for (const StepLayer& layer : terrain.steps) {
    const double s = Eigen::Vector2d(x, y).dot(Direction(layer.direction_deg)) - layer.position_m;
    height += layer.rise_m * Ramp(s, layer.transition_m);
  }
  for (const DitchLayer& layer : terrain.ditches) {
    const Eigen::Vector2d along = Direction(layer.direction_deg);
    const Eigen::Vector2d offset = Eigen::Vector2d(x, y) - layer.center_xy_m;
    const double distance = std::abs(offset.x() * along.y() - offset.y() * along.x());
    const double half_bottom = 0.5 * layer.bottom_width_m;
    double depth_fraction = 0.0;
    if (distance <= half_bottom) {
      depth_fraction = 1.0;
    } else if (layer.wall_width_m > 0.0 && distance < half_bottom + layer.wall_width_m) {
      depth_fraction = 1.0 - (distance - half_bottom) / layer.wall_width_m;
    }
    height -= layer.depth_m * depth_fraction;
  }
  return height;
}

void PlaceRandom(const WorldSpec& spec, std::uint64_t world_key, const HeightGrid& grid, std::vector<Prism>* obstacles,
                 WorldGeometrySummary* summary) {
  for (std::size_t set_index = 0; set_index < spec.random_obstacles.size(); ++set_index) {
    const RandomObstacles& set = spec.random_obstacles[set_index];
    RandomStream random(StreamKey(world_key, set_index, "world.random_obstacles"));
    const Eigen::Vector2d along = set.along_range_m[1] > set.along_range_m[0] ? set.along_range_m : spec.x_range_m;
    const Eigen::Vector2d across = set.across_range_m[1] > set.across_range_m[0] ? set.across_range_m : spec.y_range_m;
    const auto count = static_cast<std::size_t>(std::llround(set.per_100m * (along[1] - along[0]) / 100.0));
    summary->random_obstacles_requested += count;
    for (std::size_t n = 0; n < count; ++n) {
      for (int attempt = 0; attempt < 100; ++attempt) {
        const Eigen::Vector3d size(random.Uniform(set.size_min_m.x(), set.size_max_m.x()),
                                   random.Uniform(set.size_min_m.y(), set.size_max_m.y()),
                                   random.Uniform(set.size_min_m.z(), set.size_max_m.z()));
        const Eigen::Vector2d center(random.Uniform(along[0], along[1]), random.Uniform(across[0], across[1]));
        const double yaw = random.Uniform(-set.max_yaw_deg, set.max_yaw_deg) * kDegToRad;
        std::vector<Eigen::Vector2d> polygon;
        if (set.kind == ObstacleKind::kCylinder) {
          polygon = CircleFootprint(center, size.x(), 32);
        } else {  // "box" and "wall" are both rectangles (a wall is a thin box)
          polygon = RectangleFootprint(center, size.x(), size.y(), yaw);
        }
        double radius = 0.0;
        bool inside = true;
        for (const auto& p : polygon) {
          radius = std::max(radius, (p - center).norm());
          inside = inside && p.x() >= spec.x_range_m[0] && p.x() <= spec.x_range_m[1] && p.y() >= spec.y_range_m[0] &&
                   p.y() <= spec.y_range_m[1];
        }
        if (!inside) continue;
        if ((center - spec.start_pad_xy_m).norm() < spec.start_pad_radius_m + radius) continue;
        const bool overlaps = std::any_of(obstacles->begin(), obstacles->end(), [&](const Prism& other) {
          return (other.center_xy_m - center).norm() < other.bounding_radius_m + radius + set.min_gap_m;
        });
        if (overlaps) continue;
        obstacles->push_back(MakePrism(set.kind, std::move(polygon), size.z(), grid));
        ++summary->random_obstacles_placed;
        break;
      }
    }
  }
}

}  // namespace

double GradientNoise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::uint32_t>(static_cast<std::int64_t>(fx));
  const auto iy = static_cast<std::uint32_t>(static_cast<std::int64_t>(fy));
  const double dx = x - fx;
  const double dy = y - fy;
  const auto base = static_cast<std::uint32_t>(Mix64(seed));
  auto corner = [base](std::uint32_t cx, std::uint32_t cy, double ox, double oy) {
    const Eigen::Vector2d& g = LatticeGradient(base, cx, cy);
    return g.x() * ox + g.y() * oy;
  };
  const double n00 = corner(ix, iy, dx, dy);
  const double n10 = corner(ix + 1U, iy, dx - 1.0, dy);
  const double n01 = corner(ix, iy + 1U, dx, dy - 1.0);
  const double n11 = corner(ix + 1U, iy + 1U, dx - 1.0, dy - 1.0);
  const double u = Fade(dx);
  const double v = Fade(dy);
  const double bottom = n00 + u * (n10 - n00);
  const double top = n01 + u * (n11 - n01);
  return std::numbers::sqrt2 * (bottom + v * (top - bottom));
}

HeightGrid::HeightGrid(const Eigen::Vector2d& origin_xy_m, double resolution_m, int nx, int ny, double height_m)
    : origin_xy_m_(origin_xy_m),
      resolution_m_(resolution_m),
      nx_(nx),
      ny_(ny),
      heights_(HugePageVector(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), height_m)) {}

double HeightGrid::HeightAt(double x_m, double y_m) const {
  const double u = (x_m - origin_xy_m_.x()) / resolution_m_;
  const double v = (y_m - origin_xy_m_.y()) / resolution_m_;
  const int i = std::clamp(static_cast<int>(std::floor(u)), 0, nx_ - 2);
  const int j = std::clamp(static_cast<int>(std::floor(v)), 0, ny_ - 2);
  const double fu = u - i;
  const double fv = v - j;
  const double h00 = Node(i, j);
  const double h10 = Node(i + 1, j);
  const double h01 = Node(i, j + 1);
  const double h11 = Node(i + 1, j + 1);
  if (fu + fv <= 1.0) return h00 + (h10 - h00) * fu + (h01 - h00) * fv;
  return h11 + (h01 - h11) * (1.0 - fu) + (h10 - h11) * (1.0 - fv);
}

double HeightGrid::min_height_m() const { return *std::min_element(heights_.begin(), heights_.end()); }
double HeightGrid::max_height_m() const { return *std::max_element(heights_.begin(), heights_.end()); }

bool Prism::Contains(double x_m, double y_m) const {
  for (std::size_t k = 0; k < polygon_xy_m.size(); ++k) {
    const Eigen::Vector2d& a = polygon_xy_m[k];
    const Eigen::Vector2d& b = polygon_xy_m[(k + 1) % polygon_xy_m.size()];
    const double cross = (b.x() - a.x()) * (y_m - a.y()) - (b.y() - a.y()) * (x_m - a.x());
    if (cross < 0.0) return false;
  }
  return true;
}

double WorldGeometry::SurfaceHeightAt(double x_m, double y_m) const {
  double height = flat ? spec.ground_height_m : terrain.HeightAt(x_m, y_m);
  for (const Prism& prism : obstacles) {
    if (prism.top_z_m > height && std::abs(x_m - prism.center_xy_m.x()) <= prism.bounding_radius_m &&
        std::abs(y_m - prism.center_xy_m.y()) <= prism.bounding_radius_m && prism.Contains(x_m, y_m)) {
      height = prism.top_z_m;
    }
  }
  return height;
}

std::uint64_t WorldKey(const WorldSpec& spec, std::uint64_t campaign_seed, std::uint64_t flight_index) {
  return spec.seed_per_flight ? StreamKey(campaign_seed, flight_index, "world") : StreamKey(spec.seed, 0, "world");
}

std::uint64_t WorldContentHash(const WorldGeometry& world) {
  Fnv1a64 fnv;
  const std::int64_t dims[2] = {world.terrain.nx(), world.terrain.ny()};
  fnv.Bytes(dims, sizeof dims);
  fnv.Double(world.terrain.resolution_m());
  fnv.Double(world.terrain.origin_xy_m().x());
  fnv.Double(world.terrain.origin_xy_m().y());
  fnv.Double(world.spec.octomap_resolution_m);
  fnv.Double(world.spec.ceiling_m);
  fnv.Bytes(world.terrain.heights().data(), world.terrain.heights().size() * sizeof(double));
  for (const Prism& prism : world.obstacles) {
    for (const auto& p : prism.polygon_xy_m) {
      fnv.Double(p.x());
      fnv.Double(p.y());
    }
    fnv.Double(prism.base_z_m);
    fnv.Double(prism.top_z_m);
  }
  return fnv.value();
}

std::shared_ptr<const WorldGeometry> BuildWorldGeometry(const WorldSpec& spec, std::uint64_t world_key,
                                                        const BuildRegion* region) {
  auto geometry = std::make_shared<WorldGeometry>();
  geometry->spec = spec;
  geometry->world_key = world_key;
  geometry->flat = spec.terrain.IsFlat();
  const double h = spec.terrain.resolution_m;
  // The extent's grid, and the window of it that is built.
  const Eigen::Vector2d extent_origin(spec.x_range_m[0], spec.y_range_m[0]);
  const int extent_nx =
      std::max(2, static_cast<int>(std::ceil((spec.x_range_m[1] - spec.x_range_m[0]) / h - 1e-9)) + 1);
  const int extent_ny =
      std::max(2, static_cast<int>(std::ceil((spec.y_range_m[1] - spec.y_range_m[0]) / h - 1e-9)) + 1);
  int i0 = 0;
  int j0 = 0;
  int nx = extent_nx;
  int ny = extent_ny;
  if (region != nullptr) {
    const auto window = [h](double low, double high, double origin, int count, int* first, int* nodes) {
      const double a = std::floor((low - origin) / h + 1e-9);
      const double b = std::ceil((high - origin) / h - 1e-9);
      const int last = static_cast<int>(std::clamp(b, 1.0, static_cast<double>(count - 1)));
      *first = std::min(static_cast<int>(std::clamp(a, 0.0, static_cast<double>(count - 1))), last - 1);
      *nodes = last - *first + 1;
    };
    window(region->low_m.x(), region->high_m.x(), extent_origin.x(), extent_nx, &i0, &nx);
    window(region->low_m.y(), region->high_m.y(), extent_origin.y(), extent_ny, &j0, &ny);
  }
  const Eigen::Vector2d origin = i0 == 0 && j0 == 0 ? extent_origin : extent_origin + h * Eigen::Vector2d(i0, j0);
  geometry->terrain = HeightGrid(origin, h, nx, ny, spec.ground_height_m);
  HeightGrid& grid = geometry->terrain;
  if (!geometry->flat) {
    std::vector<std::uint64_t> fbm_seeds;
    std::vector<std::uint64_t> ridged_seeds;
    for (std::size_t l = 0; l < spec.terrain.fbm.size(); ++l)
      fbm_seeds.push_back(StreamKey(world_key, l, "world.terrain.fbm"));
    for (std::size_t l = 0; l < spec.terrain.ridged.size(); ++l)
      ridged_seeds.push_back(StreamKey(world_key, l, "world.terrain.ridged"));
    const TerrainSpec& t = spec.terrain;
    const bool procedural = !(t.fbm.empty() && t.ridged.empty() && t.sinusoids.empty() && t.slopes.empty() &&
                              t.steps.empty() && t.ditches.empty());
    std::vector<double> row(procedural ? static_cast<std::size_t>(grid.nx()) : 0);
    for (int j = 0; procedural && j < grid.ny(); ++j) {
      const double y = extent_origin.y() + (j0 + j) * h;
      std::fill(row.begin(), row.end(), 0.0);
      AddNoiseLayersToRow(spec.terrain, fbm_seeds, ridged_seeds, extent_origin.x(), i0, h, y, row);
      for (int i = 0; i < grid.nx(); ++i) {
        grid.Node(i, j) +=
            AddShapeLayers(spec.terrain, row[static_cast<std::size_t>(i)], extent_origin.x() + (i0 + i) * h, y);
      }
    }
    if (!spec.terrain.dem_file.empty()) {
      DemSampling dem = AddDemLayer(spec.terrain, &grid);
      geometry->summary.dem_reprojected = dem.reprojected;
      geometry->summary.dem_local_crs = std::move(dem.local_crs);
    }
    if (!spec.terrain.octomap_file.empty()) geometry->summary.scan_nodes_filled = AddOctomapLayer(spec.terrain, &grid);
  }

  for (const BoxObstacle& box : spec.boxes) {
    geometry->obstacles.push_back(
        MakePrism(ObstacleKind::kBox,
                  RectangleFootprint(box.center_xy_m, box.size_m.x(), box.size_m.y(), box.yaw_deg * kDegToRad),
                  box.size_m.z(), grid));
  }
  for (const WallObstacle& wall : spec.walls) {
    const Eigen::Vector2d line = wall.end_xy_m - wall.start_xy_m;
    geometry->obstacles.push_back(MakePrism(ObstacleKind::kWall,
                                            RectangleFootprint(0.5 * (wall.start_xy_m + wall.end_xy_m), line.norm(),
                                                               wall.thickness_m, std::atan2(line.y(), line.x())),
                                            wall.height_m, grid));
  }
  for (const CylinderObstacle& cylinder : spec.cylinders) {
    geometry->obstacles.push_back(MakePrism(ObstacleKind::kCylinder,
                                            CircleFootprint(cylinder.center_xy_m, cylinder.radius_m, cylinder.sides),
                                            cylinder.height_m, grid));
  }
  PlaceRandom(spec, world_key, grid, &geometry->obstacles, &geometry->summary);
  if (region != nullptr) {
    const Eigen::Vector2d low = grid.origin_xy_m();
    const Eigen::Vector2d high = grid.max_xy_m();
    const auto outside = [&low, &high](const Prism& prism) {
      Eigen::Vector2d box_low = prism.polygon_xy_m.front();
      Eigen::Vector2d box_high = box_low;
      for (const auto& p : prism.polygon_xy_m) {
        box_low = box_low.cwiseMin(p);
        box_high = box_high.cwiseMax(p);
      }
      return (box_high.array() < low.array()).any() || (box_low.array() > high.array()).any();
    };
    const auto kept = std::remove_if(geometry->obstacles.begin(), geometry->obstacles.end(), outside);
    geometry->summary.obstacles_outside_build = static_cast<std::size_t>(geometry->obstacles.end() - kept);
    geometry->obstacles.erase(kept, geometry->obstacles.end());
  }

  return geometry;
}

}  // namespace ridgeline::world
