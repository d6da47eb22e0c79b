#include "world/dem_raster.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "world/collision_world.h"
#include "world/occupancy_map.h"
#include "world/world_export.h"

namespace ridgeline::world {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  auto path =
      std::filesystem::temp_directory_path() / ("ridgeline_dem_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

/// The message AddDemLayer refuses the DEM `path` with (on a 9 x 9 grid of
/// 0.25 m), or "accepted" when it takes it.
std::string RefusalOf(const std::filesystem::path& path) {
  TerrainSpec terrain;
  terrain.dem_file = path.string();
  HeightGrid grid(Eigen::Vector2d::Zero(), 0.25, 9, 9, 0.0);
  try {
    AddDemLayer(terrain, &grid);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "accepted";
}

/// An ESRI ASCII grid of 21 x 11 cells of 1 m whose lower-left corner is at
/// (1000, 5000); the cell in column c, row r from the bottom holds
/// 100 + 0.5 c + 0.25 r (a plane), so bilinear resampling is exact.
std::filesystem::path WritePlaneGrid(const std::filesystem::path& dir) {
  auto path = dir / "plane.asc";
  std::ofstream out(path);
  out << "ncols 21\nnrows 11\nxllcorner 1000\nyllcorner 5000\ncellsize 1\nNODATA_value -9999\n";
  for (int row_from_top = 0; row_from_top < 11; ++row_from_top) {
    const int r = 10 - row_from_top;
    for (int c = 0; c < 21; ++c) out << (100.0 + 0.5 * c + 0.25 * r) << (c + 1 < 21 ? " " : "\n");
  }
  return path;
}

WorldSpec DemWorld(const std::string& file) {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(0.0, 19.0);
  spec.y_range_m = Eigen::Vector2d(0.0, 9.0);
  spec.ceiling_m = 50.0;
  spec.terrain.resolution_m = 0.25;
  spec.terrain.dem_file = file;
  spec.terrain.dem_origin_xy = Eigen::Vector2d(1000.5, 5000.5);  // world (0, 0) on the centre of cell (0, 0)
  spec.terrain.dem_subtract_minimum = false;
  spec.terrain.dem_vertical_offset_m = -100.0;  // datum shift to world z
  return spec;
}

TEST(DemRasterTest, GivenAsciiGridThenExtentAndHeightsAreResampledExactly) {
  const auto dir = TempDir("plane");
  const WorldSpec spec = DemWorld(WritePlaneGrid(dir).string());
  ASSERT_TRUE(spec.Validate().empty());
  const auto world = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  EXPECT_EQ(world->terrain.nx(), 77);
  EXPECT_EQ(world->terrain.ny(), 37);
  // World (x, y) is DEM cell (x, y) from the bottom-left: z = 0.5 x + 0.25 y.
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, std::pair{19.0, 9.0}, std::pair{7.25, 3.5}, std::pair{12.6, 8.1}}) {
    EXPECT_NEAR(world->SurfaceHeightAt(x, y), 0.5 * x + 0.25 * y, 1e-9) << x << ", " << y;
  }
  const CollisionWorld exact(world);
  Ray ray;
  ray.origin_m = Eigen::Vector3d(7.3, 4.1, 30.0);
  const RayHit hit = exact.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(30.0 - hit.range_m, 0.5 * 7.3 + 0.25 * 4.1, 1e-6);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenFeetAndMinimumSubtractionThenUnitsAndDatumApply) {
  const auto dir = TempDir("feet");
  WorldSpec spec = DemWorld(WritePlaneGrid(dir).string());
  spec.terrain.dem_vertical_scale = 0.3048;
  spec.terrain.dem_vertical_offset_m = 0.0;
  spec.terrain.dem_subtract_minimum = true;
  const auto world = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  EXPECT_NEAR(world->SurfaceHeightAt(0.0, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(world->SurfaceHeightAt(10.0, 4.0), 0.3048 * (0.5 * 10.0 + 0.25 * 4.0), 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenMissingCorruptUnsupportedOrTooSmallFilesThenRefusedClearly) {
  const auto dir = TempDir("bad");
  auto message = [](const WorldSpec& spec) {
    try {
      BuildWorldGeometry(spec, 0);
    } catch (const std::runtime_error& error) {
      return std::string(error.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message(DemWorld((dir / "none.tif").string())), "DEM " + (dir / "none.tif").string() + ": no such file");
  std::ofstream(dir / "corrupt.tif") << std::string("II*\0 this is not a tiff", 23);  // TIFF magic, then junk
  EXPECT_NE(message(DemWorld((dir / "corrupt.tif").string())).find("not a raster GDAL can read"), std::string::npos);
  std::ofstream(dir / "notes.txt") << "hello\n";
  EXPECT_NE(message(DemWorld((dir / "notes.txt").string())).find("not a raster GDAL can read"), std::string::npos);
  WorldSpec wide = DemWorld(WritePlaneGrid(dir).string());
  wide.x_range_m = Eigen::Vector2d(0.0, 40.0);
  EXPECT_NE(message(wide).find("does not cover the corridor"), std::string::npos) << message(wide);
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenGeographicCrsWhoseCellsAreNoPlaceOnEarthThenRefusedAsNoPointOnTheGlobe) {
  // The plane grid's coordinates (about 1000, 5000) read as degrees: the
  // corridor origin placed there is no longitude/latitude, so nothing can be
  // reprojected and the message says which origin field to set.
  const auto dir = TempDir("geographic");
  const auto grid = WritePlaneGrid(dir);
  std::ofstream(dir / "plane.prj")
      << R"(GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],)"
      << R"(PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]])";
  try {
    BuildWorldGeometry(DemWorld(grid.string()), 0);
    ADD_FAILURE() << "accepted a DEM whose degrees are out of range";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("is not a point on the globe"), std::string::npos) << error.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenProjectedCrsInFeetThenWorldMetresAreConvertedToFeet) {
  const auto dir = TempDir("feet_crs");
  const auto grid = WritePlaneGrid(dir);
  // A local transverse Mercator in international feet: 1 world metre is
  // 1 / 0.3048 DEM units, so world x = 0.3048 m reads DEM cell 1.
  std::ofstream(dir / "plane.prj")
      << R"(PROJCS["local_ft",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],)"
      << R"(PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],)"
      << R"(PARAMETER["False_Easting",0.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",0.0],)"
      << R"(PARAMETER["Scale_Factor",1.0],PARAMETER["Latitude_Of_Origin",0.0],UNIT["Foot",0.3048]])";
  WorldSpec spec = DemWorld(grid.string());
  spec.x_range_m = Eigen::Vector2d(0.0, 19.0 * 0.3048);
  spec.y_range_m = Eigen::Vector2d(0.0, 9.0 * 0.3048);
  spec.terrain.resolution_m = 0.3048 / 4.0;
  const auto world = BuildWorldGeometry(spec, 0);
  EXPECT_NEAR(world->SurfaceHeightAt(0.3048 * 6.0, 0.3048 * 2.0), 0.5 * 6.0 + 0.25 * 2.0, 1e-9);
  std::filesystem::remove_all(dir);
}

// A zero pixel size made every pixel coordinate NaN or infinite, which passed
// the coverage test (every comparison with NaN is false) and was cast to int.
TEST(DemRasterTest, GivenZeroCellSizeThenRefusedAsDegenerateGeotransform) {
  const auto dir = TempDir("zero_cell");
  const auto path = dir / "zero.asc";
  std::ofstream(path) << "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0\n1 2\n3 4\n";
  TerrainSpec terrain;
  terrain.dem_file = path.string();
  HeightGrid grid(Eigen::Vector2d::Zero(), 0.5, 3, 3, 0.0);
  try {
    AddDemLayer(terrain, &grid);
    ADD_FAILURE() << "a zero cell size was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string() + ": has a degenerate geotransform"), std::string::npos)
        << error.what();
  }
  std::filesystem::remove_all(dir);
}

// Found by tests/fuzz/dem_fuzzer.cc: a header declaring 2 x 444 cells in a
// file of a few bytes sent GDAL's ESRI ASCII grid driver into a search that
// ran for more than 10 minutes.
TEST(DemRasterTest, GivenAnAsciiGridHeaderDeclaringMoreCellsThanTheFileHoldsThenRefusedBeforeGdalReadsIt) {
  const auto dir = TempDir("short_grid");
  const auto path = dir / "short.asc";
  std::ofstream(path, std::ios::binary) << "ncols 2\nnrows 444\nxllcorner -1\nyllcorner -1\ncellsize 2\n1 2\n3 4\n";
  const std::string refusal = RefusalOf(path);
  EXPECT_NE(refusal.find(path.string() + ": ESRI ASCII grid header declares 2 x 444 cells"), std::string::npos)
      << refusal;
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenAnAsciiGridHeaderDeclaringNrowsTwiceThenRefusedBeforeGdalReadsIt) {
  // Found by the DEM fuzzer: "nrows 88" then "nrows 8" passed the size check
  // on the second value while GDAL read the first and did not return.
  const auto dir = TempDir("twice_grid");
  const auto path = dir / "twice.asc";
  std::ofstream(path, std::ios::binary) << "ncols 8\nnrows 88\nnrows 8\nxllcorner -1\nyllcorner -1\ncellsize 0.5\n"
                                           "NODATA_value -9999\n"
                                        << std::string(8 * 8 * 2, '1');
  const std::string refusal = RefusalOf(path);
  EXPECT_NE(refusal.find(path.string() + ": ESRI ASCII grid header declares nrows twice"), std::string::npos)
      << refusal;
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenAGridWhoseFirstTokenIsMangledThenItsHeaderIsStillReadAsGdalReadsIt) {
  // Found by the DEM fuzzer: GDAL takes any file starting with "ncols" (in
  // any case) for an ESRI grid; a mangled first token ("ncols\x8f8") hid the
  // header from the size check and GDAL did not return. Now refused as a
  // grid without a well-formed ncols line.
  const auto dir = TempDir("mangled_grid");
  const auto path = dir / "mangled.asc";
  std::ofstream(path, std::ios::binary) << "ncols\x8f"
                                           "8\nNROWS 88\nncols 8\nxllcorner -1\nyllcorner -1\ncellsize 0.5\n1 2 3 4\n";
  const std::string refusal = RefusalOf(path);
  EXPECT_NE(refusal.find(path.string() + ": ESRI ASCII grid header: ncols must be a positive integer and is missing"),
            std::string::npos)
      << refusal;
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenAnAsciiGridWithJunkOrMissingValuesThenRefusedNamingWhatIsWrong) {
  // Found by the DEM fuzzer: junk among a grid's values also kept GDAL from
  // returning. A grid must hold exactly ncols x nrows numbers.
  const auto dir = TempDir("junk_grid");
  const std::string header = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1 2\n3 x4\n", ": ESRI ASCII grid: value 4 is not a number: \"x4\""},
      {"1 2\n3\n", ": ESRI ASCII grid holds 3 values; its header declares 2 x 2 = 4"},
      {"1 2\n3 4 5\n", ": ESRI ASCII grid holds 5 values; its header declares 2 x 2 = 4"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto path = dir / ("junk" + std::to_string(i) + ".asc");
    std::ofstream(path, std::ios::binary) << header << cases[i].first;
    const std::string refusal = RefusalOf(path);
    EXPECT_NE(refusal.find(path.string() + cases[i].second), std::string::npos) << cases[i].first << ": " << refusal;
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenAScaleThatOverflowsThenRefusedNamingThePoint) {
  const auto dir = TempDir("overflow");
  TerrainSpec terrain;
  terrain.dem_file = WritePlaneGrid(dir).string();
  terrain.dem_origin_xy = Eigen::Vector2d(1000.5, 5000.5);
  terrain.dem_vertical_scale = 1e307;  // 100 m * 1e307 overflows to +inf
  HeightGrid grid(Eigen::Vector2d::Zero(), 1.0, 3, 3, 0.0);
  try {
    AddDemLayer(terrain, &grid);
    ADD_FAILURE() << "an infinite height was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("height at world point (0, 0) is not finite after scaling"),
              std::string::npos)
        << error.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenARasterMuchLargerThanTheCorridorThenOnlyItsWindowIsReadAndHeightsAreExact) {
  // Given the 21 x 11 plane grid and a 2 x 2 m corridor in its middle (world
  // (0, 0) on the centre of cell (8, 4)), when resampled, then every node is
  // 0.5 c + 0.25 r of its cell coordinates (the plane's formula, by hand).
  const auto dir = TempDir("window");
  TerrainSpec terrain;
  terrain.dem_file = WritePlaneGrid(dir).string();
  terrain.dem_origin_xy = Eigen::Vector2d(1008.5, 5004.5);
  terrain.dem_subtract_minimum = false;
  terrain.dem_vertical_offset_m = -100.0;
  HeightGrid grid(Eigen::Vector2d::Zero(), 0.5, 5, 5, 0.0);
  AddDemLayer(terrain, &grid);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(grid.Node(i, j), 0.5 * (8 + 0.5 * i) + 0.25 * (4 + 0.5 * j), 1e-9) << i << "," << j;
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenABuildRegionThenTheDemNeedCoverOnlyTheRegionAndItsHeightsAreExact) {
  // Given the 19 x 9 m plane grid under an extent 40 m wide: the whole extent
  // is refused (the raster does not cover it), its region over the grid is
  // built, and every point there is z = 0.5 x + 0.25 y, the plane by hand.
  const auto dir = TempDir("region");
  WorldSpec spec = DemWorld(WritePlaneGrid(dir).string());
  spec.x_range_m = Eigen::Vector2d(-20.0, 20.0);
  spec.y_range_m = Eigen::Vector2d(-20.0, 20.0);
  ASSERT_TRUE(spec.Validate().empty());
  EXPECT_THROW(BuildWorldGeometry(spec, WorldKey(spec, 0, 0)), std::runtime_error);
  const BuildRegion region{{2.1, 1.3}, {15.9, 7.6}};
  const auto world = BuildWorldGeometry(spec, WorldKey(spec, 0, 0), &region);
  EXPECT_NEAR(world->terrain.origin_xy_m().x(), 2.0, 1e-12);
  EXPECT_NEAR(world->terrain.max_xy_m().y(), 7.75, 1e-12);
  for (const auto& [x, y] : {std::pair{2.1, 1.3}, std::pair{15.9, 7.6}, std::pair{7.25, 3.5}, std::pair{12.6, 5.1}}) {
    EXPECT_NEAR(world->SurfaceHeightAt(x, y), 0.5 * x + 0.25 * y, 1e-9) << x << ", " << y;
  }
  // A region reaching past the raster is refused as the extent is, naming the point.
  const BuildRegion beyond{{2.1, 1.3}, {15.9, 15.0}};
  try {
    BuildWorldGeometry(spec, WorldKey(spec, 0, 0), &beyond);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("does not cover the corridor"), std::string::npos) << error.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenOneOrFourThreadsThenTheSampledHeightsAreTheSameBitForBit) {
  // Given the plane grid scaled from feet and shifted, sampled on a 0.07 m
  // grid (not aligned with the cells), when built in a task arena of 1 and of
  // 4 threads, then every node is equal (==) and is the plane by hand.
  const auto dir = TempDir("threads");
  TerrainSpec terrain;
  terrain.dem_file = WritePlaneGrid(dir).string();
  terrain.dem_origin_xy = Eigen::Vector2d(1000.5, 5000.5);
  terrain.dem_vertical_scale = 0.3048;
  terrain.dem_vertical_offset_m = 2.5;
  const auto build = [&terrain](int threads) {
    HeightGrid grid(Eigen::Vector2d(0.3, 0.2), 0.07, 250, 110, 1.0);
    tbb::task_arena(threads).execute([&] { AddDemLayer(terrain, &grid); });
    return grid;
  };
  const HeightGrid one = build(1);
  const HeightGrid four = build(4);
  ASSERT_EQ(one.heights(), four.heights());
  // Minimum subtracted: node (0, 0) is the lowest; +1 is the grid's own base.
  const auto plane = [](double x, double y) { return 0.3048 * (0.5 * x + 0.25 * y); };
  for (int j = 0; j < four.ny(); j += 9) {
    for (int i = 0; i < four.nx(); i += 11) {
      const double x = 0.3 + 0.07 * i;
      const double y = 0.2 + 0.07 * j;
      EXPECT_NEAR(four.Node(i, j), 1.0 + plane(x, y) - plane(0.3, 0.2), 1e-9) << i << "," << j;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenAnEnclosingLoopAlreadyCancelledThenTheDemIsStillSampledWhole) {
  // Given a campaign-like parallel loop whose group is cancelled (another
  // flight threw) before a flight in it builds its DEM world, when the world
  // is built, then every node is sampled: equal (==) to a build outside any
  // loop, not left part-built.
  const auto dir = TempDir("cancelled");
  TerrainSpec terrain;
  terrain.dem_file = WritePlaneGrid(dir).string();
  terrain.dem_origin_xy = Eigen::Vector2d(1000.5, 5000.5);
  const HeightGrid empty(Eigen::Vector2d(0.3, 0.2), 0.07, 250, 110, 0.0);
  HeightGrid reference = empty;
  AddDemLayer(terrain, &reference);
  HeightGrid inside = empty;
  tbb::task_group_context campaign;
  tbb::task_arena(2).execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, 1),
        [&](const tbb::blocked_range<int>&) {
          campaign.cancel_group_execution();
          AddDemLayer(terrain, &inside);
        },
        campaign);
  });
  EXPECT_TRUE(campaign.is_group_execution_cancelled());
  EXPECT_EQ(inside.heights(), reference.heights());
  std::filesystem::remove_all(dir);
}

TEST(DemRasterTest, GivenANoDataCellUnderTheCorridorThenRefusedNamingTheCell) {
  // Given the plane grid with cell (6, 3 from the top) no-data, a corridor
  // whose bilinear support holds it is refused naming it; one beside it is
  // built.
  const auto dir = TempDir("nodata");
  const auto path = dir / "holes.asc";
  {
    std::ofstream out(path);
    out << "ncols 21\nnrows 11\nxllcorner 1000\nyllcorner 5000\ncellsize 1\nNODATA_value -9999\n";
    for (int row_from_top = 0; row_from_top < 11; ++row_from_top) {
      for (int c = 0; c < 21; ++c) {
        out << (c == 6 && row_from_top == 3 ? -9999.0 : 100.0 + 0.5 * c) << (c + 1 < 21 ? " " : "\n");
      }
    }
  }
  TerrainSpec terrain;
  terrain.dem_file = path.string();
  terrain.dem_origin_xy = Eigen::Vector2d(1000.5, 5000.5);  // world (0, 0) on the centre of cell (0, 10 from the top)
  HeightGrid over(Eigen::Vector2d(4.0, 5.0), 0.5, 7, 5, 0.0);  // x 4..7, y 5..7: holds cell (6, 7 from the bottom)
  try {
    AddDemLayer(terrain, &over);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(
        std::string(error.what()).find(path.string() + ": has a no-data cell at column 6, row 3 inside the corridor"),
        std::string::npos)
        << error.what();
  }
  HeightGrid beside(Eigen::Vector2d(10.0, 5.0), 0.5, 7, 5, 0.0);
  EXPECT_NO_THROW(AddDemLayer(terrain, &beside));
  std::filesystem::remove_all(dir);
}

TEST(OctomapFileTest, GivenExportedMapThenItLoadsAndRaysHitTheSameVoxels) {
  const auto dir = TempDir("bt");
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 8.0);
  spec.y_range_m = Eigen::Vector2d(-2.0, 2.0);
  spec.boxes.push_back({Eigen::Vector2d(3.0, 0.0), Eigen::Vector3d(1.0, 1.0, 0.5), 0.0});
  const OccupancyMap map(spec);
  WriteOctomapBt(map, (dir / "map.bt").string());
  const auto loaded = OccupancyMap::FromFile((dir / "map.bt").string());
  EXPECT_EQ(loaded->geometry(), nullptr);
  Ray ray;
  ray.origin_m = Eigen::Vector3d(3.01, 0.02, 2.0);
  const RayHit hit = loaded->CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 1.5, 1e-6);                            // the box top is on the voxel grid
  EXPECT_NEAR(hit.range_m, map.CastRayStock(ray).range_m, 1e-6);  // stock works in float
  EXPECT_THROW(OccupancyMap::FromFile((dir / "missing.bt").string()), std::runtime_error);
  std::ofstream(dir / "junk.bt") << "not an octomap";
  EXPECT_THROW(OccupancyMap::FromFile((dir / "junk.bt").string()), std::runtime_error);
  std::ofstream(dir / "map.ot") << "x";
  try {
    OccupancyMap::FromFile((dir / "map.ot").string());
    ADD_FAILURE() << "accepted .ot";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("unsupported format"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST(OctomapFileTest, GivenBtFileAsTerrainThenTheWorldIsItsTopSurfaceAndFlies) {
  const auto dir = TempDir("bt_terrain");
  WorldSpec scanned;
  scanned.x_range_m = Eigen::Vector2d(-2.0, 8.0);
  scanned.y_range_m = Eigen::Vector2d(-2.0, 2.0);
  scanned.boxes.push_back({Eigen::Vector2d(3.0, 0.0), Eigen::Vector3d(1.0, 1.0, 0.5), 0.0});
  WriteOctomapBt(OccupancyMap(scanned), (dir / "scan.bt").string());

  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-1.5, 7.5);
  spec.y_range_m = Eigen::Vector2d(-1.5, 1.5);
  spec.terrain.resolution_m = 0.05;
  spec.terrain.octomap_file = (dir / "scan.bt").string();
  const auto world = BuildWorldGeometry(spec, 0);
  EXPECT_FALSE(world->flat);
  // Ground voxels end at z = 0, the box's at 0.5; nodes inside the footprint
  // (x in [2.5, 3.5)) read the box top.
  EXPECT_NEAR(world->terrain.HeightAt(0.0, 0.0), 0.0, 1e-6);
  EXPECT_NEAR(world->terrain.HeightAt(3.0, 0.2), 0.5, 1e-6);
  const CollisionWorld exact(world);
  Ray ray;
  ray.origin_m = Eigen::Vector3d(3.0, 0.2, 2.0);
  ASSERT_TRUE(exact.CastRay(ray).hit);
  EXPECT_NEAR(exact.CastRay(ray).range_m, 1.5, 1e-6);
  EXPECT_NEAR(OccupancyMap(world).CastRay(ray).range_m, 1.5, 1e-6);

  spec.x_range_m = Eigen::Vector2d(-1.5, 20.0);
  try {
    BuildWorldGeometry(spec, 0);
    ADD_FAILURE() << "accepted a corridor beyond the scan";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("the scan does not cover the corridor"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridgeline::world
