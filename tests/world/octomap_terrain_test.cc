// A scanned .bt with holes as terrain: holes filled from the nearest scanned
// column (checked against a brute-force search over every covered node),
// refused above the stated fraction or beyond the fill radius; and OctoMap
// prints nothing while it reads.
#include "world/octomap_terrain.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "world/occupancy_map.h"

namespace ridgeline::world {
namespace {

constexpr double kVoxel = 0.1;

/// Surface of the test scan: a 0.1 m staircase along x and a ramp along y, on the voxel grid.
double ScanTop(int i, int j) { return kVoxel * ((i / 7) % 4) + kVoxel * std::abs(j % 5); }

/// Writes a .bt of columns i in [-20, 60), j in [-15, 15) (voxel indices;
/// column (i, j) spans x in [0.1 i, 0.1 (i + 1))) whose top voxel ends at
/// ScanTop(i, j), except the columns in `holes`.
std::string WriteScan(const std::string& name, const std::set<std::pair<int, int>>& holes) {
  octomap::OcTree tree(kVoxel);
  for (int i = -20; i < 60; ++i) {
    for (int j = -15; j < 15; ++j) {
      if (holes.contains({i, j})) continue;
      const double z = ScanTop(i, j) - 0.5 * kVoxel;
      tree.updateNode(octomap::point3d(static_cast<float>((i + 0.5) * kVoxel), static_cast<float>((j + 0.5) * kVoxel),
                                       static_cast<float>(z)),
                      true);
    }
  }
  const auto path =
      std::filesystem::temp_directory_path() / ("ridgeline_octomap_terrain_" + std::to_string(::getpid()) + name);
  EXPECT_TRUE(tree.writeBinary(path.string()));
  return path.string();
}

/// Holes: `percent` % of the columns i in [-10, 50), j in [-10, 10), scattered.
std::set<std::pair<int, int>> Holes(int percent) {
  std::set<std::pair<int, int>> holes;
  for (int i = -10; i < 50; ++i) {
    for (int j = -10; j < 10; ++j) {
      if (((i * 37 + j * 101 + 7) % 100 + 100) % 100 < percent) holes.insert({i, j});
    }
  }
  return holes;
}

/// Corridor x in [-1.05, 4.95], y in [-1.05, 0.95]: nodes on column centres.
TerrainSpec ScanTerrain(const std::string& file) {
  TerrainSpec terrain;
  terrain.resolution_m = kVoxel;
  terrain.octomap_file = file;
  return terrain;
}
HeightGrid CorridorGrid() { return HeightGrid(Eigen::Vector2d(-1.05, -1.05), kVoxel, 61, 21, 0.0); }

TEST(OctomapTerrainTest, GivenAScanWithThreePercentHolesThenEachIsFilledFromItsNearestScannedColumn) {
  const std::set<std::pair<int, int>> holes = Holes(3);
  const std::string file = WriteScan("three.bt", holes);
  HeightGrid grid = CorridorGrid();
  const std::size_t filled = AddOctomapLayer(ScanTerrain(file), &grid);
  // Node (n, m) is column (n - 11, m - 11).
  std::size_t expected_holes = 0;
  for (int m = 0; m < grid.ny(); ++m) {
    for (int n = 0; n < grid.nx(); ++n) {
      const int i = n - 11;
      const int j = m - 11;
      if (!holes.contains({i, j})) {
        EXPECT_NEAR(grid.Node(n, m), ScanTop(i, j), 1e-6) << i << "," << j;
        continue;
      }
      ++expected_holes;
      // Brute force: the nearest scanned nodes; the fill must take one of their heights.
      double nearest = std::numeric_limits<double>::infinity();
      std::set<long> heights_at_nearest;
      for (int mm = 0; mm < grid.ny(); ++mm) {
        for (int nn = 0; nn < grid.nx(); ++nn) {
          if (holes.contains({nn - 11, mm - 11})) continue;
          const double d = std::hypot(nn - n, mm - m);
          if (d < nearest - 1e-12) {
            nearest = d;
            heights_at_nearest.clear();
          }
          if (std::abs(d - nearest) <= 1e-12)
            heights_at_nearest.insert(std::lround(ScanTop(nn - 11, mm - 11) / kVoxel));
        }
      }
      EXPECT_TRUE(heights_at_nearest.contains(std::lround(grid.Node(n, m) / kVoxel)))
          << "hole " << i << "," << j << " filled with " << grid.Node(n, m);
    }
  }
  EXPECT_EQ(filled, expected_holes);
  const double fraction = static_cast<double>(filled) / static_cast<double>(grid.heights().size());
  EXPECT_GT(fraction, 0.02);
  EXPECT_LT(fraction, 0.04);
  std::filesystem::remove(file);
}

TEST(OctomapTerrainTest, GivenMoreHolesThanTheStatedFractionThenRefusedNamingTheFileTheFieldAndTheFraction) {
  const std::set<std::pair<int, int>> holes = Holes(8);
  const std::string file = WriteScan("eight.bt", holes);
  HeightGrid grid = CorridorGrid();
  char fraction[32];
  std::snprintf(fraction, sizeof fraction, "%.4g",
                static_cast<double>(holes.size()) / static_cast<double>(grid.heights().size()));
  try {
    AddOctomapLayer(ScanTerrain(file), &grid);
    ADD_FAILURE() << "8 % holes accepted under the default limit 0.05";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("OctoMap " + file + ": "), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(holes.size()) + " of the corridor's 1281 heightfield nodes (fraction " +
                        fraction + ")"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("more than terrain/octomap_max_hole_fraction = 0.05"), std::string::npos) << what;
  }
  // A stated limit above it accepts the same scan.
  TerrainSpec lenient = ScanTerrain(file);
  lenient.octomap_max_hole_fraction = 0.1;
  HeightGrid accepted = CorridorGrid();
  EXPECT_GT(AddOctomapLayer(lenient, &accepted), 0u);
  std::filesystem::remove(file);
}

TEST(OctomapTerrainTest, GivenAHoleWiderThanTheFillRadiusThenRefusedAsNotCovered) {
  // A 9 x 9 column hole: its centre is 0.5 m from the nearest scanned column.
  std::set<std::pair<int, int>> holes;
  for (int i = 10; i < 19; ++i) {
    for (int j = -5; j < 4; ++j) holes.insert({i, j});
  }
  const std::string file = WriteScan("wide.bt", holes);
  TerrainSpec terrain = ScanTerrain(file);
  terrain.octomap_max_hole_fraction = 0.1;  // 81 of 1281 nodes
  terrain.octomap_fill_radius_m = 0.45;
  HeightGrid grid = CorridorGrid();
  try {
    AddOctomapLayer(terrain, &grid);
    ADD_FAILURE() << "a hole 0.5 m from any scanned column filled within 0.45 m";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(
        std::string(error.what())
            .find("nor within terrain/octomap_fill_radius_m = 0.45 m of it; the scan does not cover the corridor"),
        std::string::npos)
        << error.what();
  }
  terrain.octomap_fill_radius_m = 0.5;
  HeightGrid filled = CorridorGrid();
  EXPECT_EQ(AddOctomapLayer(terrain, &filled), 81u);
  std::filesystem::remove(file);
}

TEST(OctomapTerrainTest, GivenABtFileThenLoadingItPrintsNothing) {
  const std::string file = WriteScan("quiet.bt", {});
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const auto map = OccupancyMap::FromFile(file);
  HeightGrid grid = CorridorGrid();
  AddOctomapLayer(ScanTerrain(file), &grid);
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
  EXPECT_DOUBLE_EQ(map->summary().resolution_m, kVoxel);
  EXPECT_EQ(map->summary().occupied_voxels, 80u * 30u);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace ridgeline::world
