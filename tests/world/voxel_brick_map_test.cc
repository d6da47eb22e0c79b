#include "world/voxel_brick_map.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/random_stream.h"
#include "world/occupancy_map.h"

namespace ridgeline::world {
namespace {

constexpr double kResolution = 0.1;

/// Marks voxel (i, j, k) of the index space (centre ((i + 1/2) r, ...)) occupied.
void Occupy(octomap::OcTree* tree, int i, int j, int k) {
  tree->updateNode(
      octomap::point3d(static_cast<float>((i + 0.5) * kResolution), static_cast<float>((j + 0.5) * kResolution),
                       static_cast<float>((k + 0.5) * kResolution)),
      true);
}

TEST(VoxelBrickMapTest, GivenSingleVoxelsAndAPrunedBlockThenExactlyThoseVoxelsAreOccupied) {
  octomap::OcTree tree(kResolution);
  Occupy(&tree, 3, 0, -5);
  Occupy(&tree, -17, 9, 2);
  // An aligned 4 x 4 x 4 block: OctoMap prunes it into one leaf of edge 4 r.
  for (int k = 8; k < 12; ++k) {
    for (int j = 4; j < 8; ++j) {
      for (int i = 0; i < 4; ++i) Occupy(&tree, i, j, k);
    }
  }
  tree.prune();
  int coarse_leaves = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) coarse_leaves += it.getDepth() < 16 ? 1 : 0;
  ASSERT_GE(coarse_leaves, 1) << "the block was not pruned; the test would not cover coarse leaves";

  const std::unique_ptr<VoxelBrickMap> built = VoxelBrickMap::Build(tree);
  ASSERT_NE(built, nullptr);
  const VoxelBrickMap& map = *built;
  int occupied = 0;
  for (int k = -8; k < 16; ++k) {
    for (int j = -2; j < 12; ++j) {
      for (int i = -20; i < 8; ++i) occupied += map.Occupied(i, j, k) ? 1 : 0;
    }
  }
  EXPECT_EQ(occupied, 2 + 64);
  EXPECT_TRUE(map.Occupied(3, 0, -5));
  EXPECT_TRUE(map.Occupied(-17, 9, 2));
  EXPECT_TRUE(map.Occupied(3, 7, 11));
  EXPECT_FALSE(map.Occupied(4, 7, 11));
  EXPECT_FALSE(map.Occupied(3, 0, -4));
}

TEST(VoxelBrickMapTest, GivenRaysAtKnownVoxelsThenTheRangeIsTheEntryDistance) {
  octomap::OcTree tree(kResolution);
  Occupy(&tree, 3, 0, -5);  // spans x [0.3, 0.4), y [0, 0.1), z [-0.5, -0.4)
  const std::unique_ptr<VoxelBrickMap> built = VoxelBrickMap::Build(tree);
  ASSERT_NE(built, nullptr);
  const VoxelBrickMap& map = *built;
  Ray down;
  down.origin_m = Eigen::Vector3d(0.35, 0.05, 1.0);
  RayHit hit = map.CastRay(down);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.4, 1e-12);

  // 45 degrees in x-z onto the voxel's top face at x = 0.32: from (1.72, 0.05, 1.0).
  Ray slanted;
  slanted.origin_m = Eigen::Vector3d(1.72, 0.05, 1.0);
  slanted.direction = Eigen::Vector3d(-1.0, 0.0, -1.0).normalized();
  hit = map.CastRay(slanted);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.4 * std::sqrt(2.0), 1e-12);

  Ray inside;
  inside.origin_m = Eigen::Vector3d(0.35, 0.05, -0.45);
  hit = map.CastRay(inside);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.range_m, 0.0);

  Ray short_ray = down;
  short_ray.max_range_m = 1.39;
  EXPECT_FALSE(map.CastRay(short_ray).hit);
  Ray up = down;
  up.direction = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(map.CastRay(up).hit);
  Ray beside = down;
  beside.origin_m.y() = 0.1001;  // just past the voxel's y face
  EXPECT_FALSE(map.CastRay(beside).hit);
}

TEST(VoxelBrickMapTest, GivenASweepOverTheShippedScanThenEveryRayHitsWithinOneVoxelOfStockCastRay) {
  const std::string file = std::string(RIDGELINE_SOURCE_DIR) + "/campaigns/specs/data/yard_scan.bt";
  const auto map = OccupancyMap::FromFile(file);
  const double voxel = map->summary().resolution_m;
  double min_x = 0.0;
  double min_y = 0.0;
  double min_z = 0.0;
  double max_x = 0.0;
  double max_y = 0.0;
  double max_z = 0.0;
  map->tree().getMetricMin(min_x, min_y, min_z);
  map->tree().getMetricMax(max_x, max_y, max_z);
  RandomStream stream(20261218, 0, "voxel_brick_map_test.sweep");
  int rays = 0;
  int hits = 0;
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    Ray ray;
    // Origins above and inside the scan's box; rangefinder-like beams up to
    // 60 degrees off nadir, and every tenth ray in any direction.
    ray.origin_m =
        Eigen::Vector3d(min_x + (max_x - min_x) * stream.Uniform(), min_y + (max_y - min_y) * stream.Uniform(),
                        min_z + (max_z - min_z + 5.0) * stream.Uniform());
    if (n % 10 == 0) {
      ray.direction = Eigen::Vector3d(stream.Normal(), stream.Normal(), stream.Normal()).normalized();
    } else {
      const double tilt = (M_PI / 3.0) * stream.Uniform();
      const double azimuth = 2.0 * M_PI * stream.Uniform();
      ray.direction =
          Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
    }
    ray.max_range_m = 40.0;
    const RayHit ours = map->CastRay(ray);
    const RayHit stock = map->CastRayStock(ray);
    ++rays;
    if (ours.hit && stock.hit) {
      ++hits;
      worst = std::max(worst, std::abs(ours.range_m - stock.range_m));
      EXPECT_LE(std::abs(ours.range_m - stock.range_m), voxel) << "ray " << n;
    } else if (ours.hit != stock.hit) {
      // Stock castRay stops when a voxel centre lies beyond the range; a hit
      // whose entry is within range may then be missed: only within one voxel
      // diagonal of the range.
      const double range = ours.hit ? ours.range_m : stock.range_m;
      EXPECT_GE(range, ray.max_range_m - std::sqrt(3.0) * voxel) << "ray " << n << " ours " << ours.hit;
    }
  }
  EXPECT_GT(hits, rays / 2) << "the sweep should mostly hit the scan";
  RecordProperty("worst_range_difference_m", std::to_string(worst));
}

TEST(VoxelBrickMapTest, GivenLeavesSpanningTheKeySpaceThenBuildRefusesAndTheMapAnswersWithStockCastRay) {
  // The fuzz seed "shallow.bt" holds occupied leaves a few levels below the
  // root: one of them alone spans thousands of voxels per axis.
  const std::string file = std::string(RIDGELINE_SOURCE_DIR) + "/tests/fuzz/corpus/octomap/shallow.bt";
  const auto map = OccupancyMap::FromFile(file);
  unsigned shallowest = 16;
  for (auto it = map->tree().begin_leafs(); it != map->tree().end_leafs(); ++it) {
    if (map->tree().isNodeOccupied(*it)) shallowest = std::min(shallowest, it.getDepth());
  }
  ASSERT_LE(shallowest, 4U) << "the seed no longer has a huge leaf";
  EXPECT_EQ(VoxelBrickMap::Build(map->tree()), nullptr);
  Ray ray;
  ray.origin_m = Eigen::Vector3d(0.3, -0.2, 50.0);
  ray.max_range_m = 100.0;
  const RayHit ours = map->CastRay(ray);
  const RayHit stock = map->CastRayStock(ray);
  EXPECT_EQ(ours.hit, stock.hit);
  if (ours.hit) {
    EXPECT_EQ(ours.range_m, stock.range_m);
  }
}

}  // namespace
}  // namespace ridgeline::world
