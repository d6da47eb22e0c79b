#include "world/occupancy_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "world/collision_world.h"
#include "world/random_stream.h"

namespace ridgeline::world {
namespace {

struct SweepResult {
  int rays = 0;
  int exact_hits = 0;
  int leaks = 0;             // exact geometry hit, voxel map missed or was behind the surface
  int within_one_voxel = 0;  // |range_map - range_exact| <= resolution
};

/// Random rays downward and tilted up to 45 degrees, aimed so a third land
/// near a box edge. Every ray that reaches a surface exactly must reach a
/// voxel no later than the surface.
SweepResult Sweep(const WorldSpec& spec, int rays, std::uint64_t seed) {
  const CollisionWorld exact(spec);
  const OccupancyMap map(spec);
  RandomStream random(seed, 0, "sweep");
  SweepResult result;
  for (int i = 0; i < rays; ++i) {
    const auto& box = spec.boxes[static_cast<std::size_t>(i) % spec.boxes.size()];
    Eigen::Vector3d target;
    if (i % 3 == 0) {  // near an edge of the box footprint
      const double edge_x = box.center_xy_m.x() + (random.Uniform() < 0.5 ? -0.5 : 0.5) * box.size_m.x();
      target = Eigen::Vector3d(edge_x + random.Uniform(-0.1, 0.1), box.center_xy_m.y() + random.Uniform(-0.5, 0.5), 0.0);
    } else {
      target = Eigen::Vector3d(random.Uniform(spec.x_range_m[0] + 3, spec.x_range_m[1] - 3),
                               random.Uniform(spec.y_range_m[0] + 3, spec.y_range_m[1] - 3), 0.0);
    }
    const double tilt = random.Uniform(0.0, std::numbers::pi / 4.0);
    const double azimuth = random.Uniform(0.0, 2.0 * std::numbers::pi);
    const Eigen::Vector3d direction(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
    Ray ray;
    ray.origin_m = target - direction * (random.Uniform(0.5, 3.0) / std::cos(tilt));
    ray.direction = direction;
    ray.max_range_m = 10.0;
    ++result.rays;
    const RayHit truth = exact.CastRay(ray);
    if (!truth.hit) continue;
    ++result.exact_hits;
    const RayHit voxel = map.CastRay(ray);
    // A ray through a gap would miss entirely or reach the ground behind a box
    // (>= 0.4 m late). 1 cm absorbs OctoMap's single-precision traversal and
    // Bullet's GJK ray cast, which both err by millimetres at box edges.
    if (!voxel.hit || voxel.range_m > truth.range_m + 0.01) {
      ++result.leaks;
      continue;
    }
    if (std::abs(voxel.range_m - truth.range_m) <= spec.octomap_resolution_m) ++result.within_one_voxel;
  }
  return result;
}

WorldSpec GridAlignedCartonWorld() {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 12.0);
  spec.y_range_m = Eigen::Vector2d(-3.0, 3.0);
  spec.boxes.push_back({Eigen::Vector2d(4.6, 0.0), Eigen::Vector3d(1.2, 0.8, 0.48)});
  return spec;
}

TEST(OccupancyMapTest, GivenCartonWorldWhenSweepingRaysThenNoneLeaksAndAlmostAllAreWithinOneVoxel) {
  const WorldSpec spec = GridAlignedCartonWorld();
  const SweepResult result = Sweep(spec, 20000, 1);
  EXPECT_GT(result.exact_hits, 19000);
  EXPECT_EQ(result.leaks, 0);
  // The 0.48 m top is voxelised up to 0.50 m, so rays grazing the top edge
  // hit the voxel instead of the ground beyond: about 1% of this sweep, which
  // aims a third of its rays at the edges.
  EXPECT_GT(result.within_one_voxel, 0.98 * result.exact_hits);
}

TEST(OccupancyMapTest, GivenOffGridBoxWhenSweepingRaysThenNoneLeaks) {
  WorldSpec spec = GridAlignedCartonWorld();
  spec.boxes[0].center_xy_m = Eigen::Vector2d(4.613, 0.021);
  spec.boxes[0].size_m = Eigen::Vector3d(1.187, 0.793, 0.4711);
  spec.ground_height_m = 0.0123;
  EXPECT_EQ(Sweep(spec, 20000, 2).leaks, 0);
}

TEST(OccupancyMapTest, GivenFlatGroundWhenRayPointsDownThenRangeIsExact) {
  const OccupancyMap map(GridAlignedCartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(1.01, 0.37, 1.9);
  const RayHit hit = map.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.9, 1e-6);
}

TEST(OccupancyMapTest, GivenBoxTopOffTheGridThenRangeEndsAtTheVoxelTopWithinOneVoxel) {
  const OccupancyMap map(GridAlignedCartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(4.6, 0.0, 1.9);
  const RayHit hit = map.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  // 0.48 m box: its top voxel spans [0.45, 0.50], so the map reads 1.40 m.
  EXPECT_NEAR(hit.range_m, 1.40, 1e-6);
}

TEST(OccupancyMapTest, GivenRayPointingUpThenNoHit) {
  const OccupancyMap map(GridAlignedCartonWorld());
  Ray ray;
  ray.origin_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  ray.direction = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(map.CastRay(ray).hit);
}

}  // namespace
}  // namespace ridgeline::world
