#include "test_support/ray_sweep.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/random_stream.h"

namespace ridgeline::world {
namespace {

Eigen::Vector3d TiltedDown(double tilt, double azimuth) {
  return {std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), -std::cos(tilt)};
}

void Summarise(std::vector<double>* errors, SweepErrors* out) {
  out->compared = errors->size();
  if (errors->empty()) return;
  std::sort(errors->begin(), errors->end());
  auto quantile = [&](double q) {
    return (*errors)[std::min(errors->size() - 1, static_cast<std::size_t>(q * static_cast<double>(errors->size())))];
  };
  out->p50_m = quantile(0.5);
  out->p99_m = quantile(0.99);
  out->max_m = errors->back();
}

}  // namespace

std::vector<Ray> MakeSweepRays(const WorldGeometry& world, std::size_t count, std::uint64_t seed) {
  RandomStream random(seed, 0, "world.sweep");
  const WorldSpec& spec = world.spec;
  std::vector<Ray> rays;
  rays.reserve(count);
  for (std::size_t n = 0; n < count; ++n) {
    while (true) {  // redraw rays that would start inside an obstacle
      Eigen::Vector2d target;
      if (!world.obstacles.empty() && n % 3 == 0) {
        const Prism& prism = world.obstacles[n / 3 % world.obstacles.size()];
        const std::size_t edge =
            static_cast<std::size_t>(random.Uniform(0.0, static_cast<double>(prism.polygon_xy_m.size())));
        const Eigen::Vector2d& a = prism.polygon_xy_m[std::min(edge, prism.polygon_xy_m.size() - 1)];
        const Eigen::Vector2d& b = prism.polygon_xy_m[(edge + 1) % prism.polygon_xy_m.size()];
        target = a + (b - a) * random.Uniform() + Eigen::Vector2d(random.Uniform(-0.1, 0.1), random.Uniform(-0.1, 0.1));
      } else {
        target = Eigen::Vector2d(random.Uniform(spec.x_range_m[0] + 1.0, spec.x_range_m[1] - 1.0),
                                 random.Uniform(spec.y_range_m[0] + 1.0, spec.y_range_m[1] - 1.0));
      }
      const double tilt = random.Uniform(0.0, std::numbers::pi / 4.0);
      const Eigen::Vector3d direction = TiltedDown(tilt, random.Uniform(0.0, 2.0 * std::numbers::pi));
      Ray ray;
      const Eigen::Vector3d surface(target.x(), target.y(), world.SurfaceHeightAt(target.x(), target.y()));
      ray.origin_m = surface - direction * (random.Uniform(0.5, 3.0) / std::cos(tilt));
      ray.direction = direction;
      ray.max_range_m = 10.0;
      if (ray.origin_m.z() <= world.SurfaceHeightAt(ray.origin_m.x(), ray.origin_m.y()) + 0.01) continue;
      rays.push_back(ray);
      break;
    }
  }
  return rays;
}

std::vector<Ray> MakeFlightLoopRays(const WorldGeometry& world, std::size_t count, std::uint64_t seed) {
  RandomStream random(seed, 0, "world.flight_loop_rays");
  const WorldSpec& spec = world.spec;
  const double y = 0.5 * (spec.y_range_m[0] + spec.y_range_m[1]);
  const double x0 = spec.x_range_m[0] + 0.5;
  const double length = spec.x_range_m[1] - spec.x_range_m[0] - 1.0;
  const double phase_roll = random.Uniform(0.0, 6.28);
  const double phase_pitch = random.Uniform(0.0, 6.28);
  std::vector<Ray> rays;
  rays.reserve(count);
  for (std::size_t n = 0; n < count; ++n) {
    const double time = static_cast<double>(n) / 400.0;
    const double x = x0 + std::fmod(time * 1.0, length);
    const double roll = 0.17 * std::sin(0.7 * time + phase_roll);
    const double pitch = 0.17 * std::sin(0.45 * time + phase_pitch);
    Ray ray;
    ray.origin_m = Eigen::Vector3d(x, y, world.SurfaceHeightAt(x, y) + 1.9);
    ray.direction = Eigen::Vector3d(std::sin(pitch), -std::sin(roll), -std::cos(pitch) * std::cos(roll)).normalized();
    ray.max_range_m = 40.0;
    rays.push_back(ray);
  }
  return rays;
}

SweepSummary CompareRays(const CollisionWorld& exact, const OccupancyMap& map, const std::vector<Ray>& rays,
                         bool with_stock) {
  SweepSummary summary;
  const double voxel = map.summary().resolution_m;
  std::vector<double> ours_errors;
  std::vector<double> stock_errors;
  auto count = [voxel](const RayHit& truth, const RayHit& hit, SweepErrors* errors) {
    if (!hit.hit || hit.range_m > truth.range_m + voxel) ++errors->leaks;
    if (!hit.hit || std::abs(hit.range_m - truth.range_m) > voxel) ++errors->over_one_voxel;
  };
  for (const Ray& ray : rays) {
    ++summary.rays;
    const RayHit truth = exact.CastRay(ray);
    if (!truth.hit) continue;
    ++summary.exact_hits;
    const RayHit ours = map.CastRay(ray);
    if (!ours.hit || std::abs(ours.range_m - truth.range_m) > voxel) {
      bool explained = false;
      for (int k = 0; k < 4 && !explained; ++k) {
        Ray shifted = ray;
        shifted.origin_m += 5e-5 * Eigen::Vector3d(k == 0 ? 1 : k == 1 ? -1 : 0, k == 2 ? 1 : k == 3 ? -1 : 0, 0);
        const RayHit moved = map.CastRay(shifted);
        explained = moved.hit && std::abs(moved.range_m - truth.range_m) <= voxel;
      }
      if (explained) {
        ++summary.grazing;
        continue;
      }
    }
    count(truth, ours, &summary.ours);
    ours_errors.push_back(ours.hit ? std::abs(ours.range_m - truth.range_m) : std::numeric_limits<double>::infinity());
    if (with_stock) {
      const RayHit stock = map.CastRayStock(ray);
      count(truth, stock, &summary.stock);
      stock_errors.push_back(stock.hit ? std::abs(stock.range_m - truth.range_m)
                                       : std::numeric_limits<double>::infinity());
    }
  }
  Summarise(&ours_errors, &summary.ours);
  Summarise(&stock_errors, &summary.stock);
  return summary;
}

}  // namespace ridgeline::world
