// World benchmarks: build time of a 200 m x 10 m corridor at 5 cm with 20
// obstacles, and rangefinder queries per second for our query, stock
// OcTree::castRay and Bullet's rayTest on the same flight-loop rays.
//
//   build/release/benchmarks/world_benchmark [--accuracy_rays=1000000] [benchmark flags]
//
// With --accuracy_rays=N it first compares N sweep rays (down, tilted up to
// 45 degrees, a third at obstacle edges) and N flight-loop rays against
// Bullet and prints the error percentiles for ours and stock castRay.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/heap_reuse.h"
#include "test_support/ray_sweep.h"
#include "world/collision_world.h"
#include "world/occupancy_map.h"
#include "world/world_geometry.h"

namespace {

using namespace ridgeline::world;

/// The corridor: 200 m x 10 m, 5 cm voxels, fBm + ridged terrain on a
/// 0.1 m heightfield, 20 random obstacles (8 boxes, 6 walls, 6 poles).
WorldSpec Corridor() {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 198.0);
  spec.y_range_m = Eigen::Vector2d(-5.0, 5.0);
  spec.ceiling_m = 30.0;
  spec.octomap_resolution_m = 0.05;
  spec.seed = 42;
  spec.terrain.resolution_m = 0.1;
  spec.terrain.fbm.push_back({1.0, 12.0, 4, 0.5, 2.0});
  spec.terrain.ridged.push_back({0.2, 4.0, 2, 0.5, 2.0});
  const struct {
    ObstacleKind kind;
    double per_100m;
    Eigen::Vector3d min;
    Eigen::Vector3d max;
  } sets[] = {{ObstacleKind::kBox, 4.0, {0.3, 0.3, 0.2}, {1.2, 1.2, 0.8}},
              {ObstacleKind::kWall, 3.0, {0.1, 1.0, 0.5}, {0.3, 4.0, 1.5}},
              {ObstacleKind::kCylinder, 3.0, {0.05, 0.0, 0.5}, {0.3, 0.0, 3.0}}};
  for (const auto& set : sets) {
    RandomObstacles obstacles;
    obstacles.kind = set.kind;
    obstacles.per_100m = set.per_100m;
    obstacles.size_min_m = set.min;
    obstacles.size_max_m = set.max;
    obstacles.max_yaw_deg = 30.0;
    spec.random_obstacles.push_back(obstacles);
  }
  return spec;
}

struct Fixture {
  std::shared_ptr<const WorldGeometry> geometry;
  std::unique_ptr<CollisionWorld> exact;
  std::unique_ptr<OccupancyMap> map;
  std::vector<Ray> flight_rays;
  Fixture() {
    const WorldSpec spec = Corridor();
    geometry = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
    exact = std::make_unique<CollisionWorld>(geometry);
    map = std::make_unique<OccupancyMap>(geometry);
    map->tree();  // build the OcTree up front for the stock query
    flight_rays = MakeFlightLoopRays(*geometry, 100000, 1);
  }
};

const Fixture& Shared() {
  static const Fixture fixture;
  return fixture;
}

void BM_WorldBuild(benchmark::State& state) {
  const WorldSpec spec = Corridor();
  std::size_t obstacles = 0;
  for ([[maybe_unused]] auto _ : state) {
    const auto geometry = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
    const CollisionWorld exact(geometry);
    const OccupancyMap map(geometry);
    obstacles = geometry->obstacles.size();
    benchmark::DoNotOptimize(&map);
  }
  state.counters["obstacles"] = static_cast<double>(obstacles);
}
BENCHMARK(BM_WorldBuild)->Unit(benchmark::kMillisecond);

/// The Bullet world, which CollisionWorld builds on its first exact query
/// (here one ray): paid only by flights that need Bullet.
// cppcheck-suppress constParameterCallback ; Google Benchmark calls it through void(*)(State&)
void BM_CollisionWorldFirstQuery(benchmark::State& state) {
  const WorldSpec spec = Corridor();
  const auto geometry = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  const Ray ray{Eigen::Vector3d(10.0, 0.0, 5.0), Eigen::Vector3d(0.0, 0.0, -1.0), 40.0};
  for ([[maybe_unused]] auto _ : state) {
    const CollisionWorld exact(geometry);
    benchmark::DoNotOptimize(exact.CastRay(ray));
  }
}
BENCHMARK(BM_CollisionWorldFirstQuery)->Unit(benchmark::kMillisecond);

void BM_OcTreeBuild(benchmark::State& state) {
  const WorldSpec spec = Corridor();
  const auto geometry = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  std::size_t voxels = 0;
  for ([[maybe_unused]] auto _ : state) {
    const OccupancyMap map(geometry);
    map.tree();
    voxels = map.summary().occupied_voxels;
  }
  state.counters["voxels"] = static_cast<double>(voxels);
}
BENCHMARK(BM_OcTreeBuild)->Unit(benchmark::kMillisecond)->Iterations(2);

template <class Query>
void RunRays(benchmark::State& state, Query&& query) {
  const auto& rays = Shared().flight_rays;
  std::size_t n = 0;
  for ([[maybe_unused]] auto _ : state) {
    const RayHit hit = query(rays[n]);
    benchmark::DoNotOptimize(hit);
    if (++n == rays.size()) n = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_FlightLoopRay_Ours(benchmark::State& state) {
  RunRays(state, [](const Ray& ray) { return Shared().map->CastRay(ray); });
}
void BM_FlightLoopRay_StockCastRay(benchmark::State& state) {
  RunRays(state, [](const Ray& ray) { return Shared().map->CastRayStock(ray); });
}
void BM_FlightLoopRay_BulletRayTest(benchmark::State& state) {
  RunRays(state, [](const Ray& ray) { return Shared().exact->CastRay(ray); });
}
BENCHMARK(BM_FlightLoopRay_Ours);
BENCHMARK(BM_FlightLoopRay_StockCastRay);
BENCHMARK(BM_FlightLoopRay_BulletRayTest);

void PrintErrors(const char* name, const SweepErrors& errors) {
  std::printf("  %-6s compared %zu  leaks %zu  over one voxel %zu  p50 %.3g m  p99 %.3g m  max %.3g m\n", name,
              errors.compared, errors.leaks, errors.over_one_voxel, errors.p50_m, errors.p99_m, errors.max_m);
}

void AccuracySweep(std::size_t count) {
  const Fixture& fixture = Shared();
  for (const bool flight_loop : {false, true}) {
    const std::vector<Ray> rays =
        flight_loop ? MakeFlightLoopRays(*fixture.geometry, count, 2) : MakeSweepRays(*fixture.geometry, count, 3);
    const SweepSummary summary = CompareRays(*fixture.exact, *fixture.map, rays, /*with_stock=*/true);
    std::printf("%s rays: %zu cast, %zu exact hits, %zu grazing within Bullet's edge tolerance\n",
                flight_loop ? "flight-loop" : "sweep", summary.rays, summary.exact_hits, summary.grazing);
    PrintErrors("ours", summary.ours);
    PrintErrors("stock", summary.stock);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  ridgeline::KeepFreedHeapForReuse();  // as the ridgeline binary does
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--accuracy_rays=", 16) == 0) {
      AccuracySweep(static_cast<std::size_t>(std::strtoull(argv[i] + 16, nullptr, 10)));
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_count = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_count, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
