// End-to-end tests of `ridgeline world`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"
#include "world/occupancy_map.h"

namespace ridgeline {
namespace {

test::CommandResult RunRidgeline(const std::string& arguments) { return test::Ridgeline(arguments); }

std::filesystem::path TempDir(const std::string& name) {
  auto path =
      std::filesystem::temp_directory_path() / ("ridgeline_world_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path;
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

const std::string kRough = test::SourcePath("tests/world/data/rough_corridor.json");

TEST(WorldCommandTest, GivenWorldSpecThenWritesEveryFileAndTheSameHashTwice) {
  const auto first = TempDir("first");
  const auto second = TempDir("second");
  const test::CommandResult a = RunRidgeline("world " + kRough + " --out " + first.string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(RunRidgeline("world " + kRough + " --out " + second.string()).exit_code, 0);
  for (const char* file : {"preview.png", "heightmap.png", "mesh.ply", "map.bt", "world.json"}) {
    EXPECT_GT(std::filesystem::file_size(first / file), 100u) << file;
  }
  const nlohmann::json record = ReadJsonFile(first / "world.json");
  EXPECT_EQ(record["content_hash"], ReadJsonFile(second / "world.json")["content_hash"]);
  EXPECT_EQ(record["heightfield"]["nx"], 601);
  EXPECT_EQ(record["heightfield"]["ny"], 101);
  // 3 explicit obstacles plus 15 + 15 per 100 m over 60 m requested.
  EXPECT_EQ(record["random_obstacles"]["requested"], 18);
  // The .bt loads back as a voxel world with the map's resolution.
  const auto map = world::OccupancyMap::FromFile((first / "map.bt").string());
  EXPECT_DOUBLE_EQ(map->summary().resolution_m, 0.05);
  EXPECT_EQ(map->summary().occupied_voxels, record["octomap"]["occupied_voxels"].get<std::size_t>());
  std::ifstream png(first / "heightmap.png", std::ios::binary);
  std::array<unsigned char, 26> header{};
  png.read(reinterpret_cast<char*>(header.data()), header.size());
  EXPECT_EQ(header[24], 16);  // bit depth
  EXPECT_EQ(header[25], 0);   // grayscale
  std::filesystem::remove_all(first);
  std::filesystem::remove_all(second);
}

TEST(WorldCommandTest, GivenAnotherSeedThenTheHashDiffers) {
  const auto first = TempDir("seed7");
  const auto second = TempDir("seed8");
  ASSERT_EQ(RunRidgeline("world " + kRough + " --out " + first.string()).exit_code, 0);
  ASSERT_EQ(RunRidgeline("world " + kRough + " --seed 8 --out " + second.string()).exit_code, 0);
  EXPECT_NE(ReadJsonFile(first / "world.json")["content_hash"], ReadJsonFile(second / "world.json")["content_hash"]);
  std::filesystem::remove_all(first);
  std::filesystem::remove_all(second);
}

TEST(WorldCommandTest, GivenCampaignSpecThenItsWorldIsBuilt) {
  const auto out = TempDir("carton");
  const test::CommandResult result =
      RunRidgeline("world " + test::SourcePath("campaigns/specs/carton_box.json") + " --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json record = ReadJsonFile(out / "world.json");
  ASSERT_EQ(record["obstacles"].size(), 1u);
  EXPECT_DOUBLE_EQ(record["obstacles"][0]["top_z_m"].get<double>(), 0.48);
  std::filesystem::remove_all(out);
}

TEST(WorldCommandTest, GivenBadWorldThenRefusedWithPathAndRange) {
  const auto dir = TempDir("bad");
  std::filesystem::create_directories(dir);
  const auto spec = dir / "bad.json";
  std::ofstream(spec)
      << R"({"terrain": {"resolution_m": -1, "fbm": [{"amplitude_m": 1, "base_wavelength_m": 5, "octaves": 0}]}})";
  const test::CommandResult result = RunRidgeline("world " + spec.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(result.exit_code, 65);
  EXPECT_NE(result.output.find("/terrain/resolution_m: expected a number in [0.01, 10], found -1"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("/terrain/fbm/0/octaves: expected an integer in [1, 16], found 0"), std::string::npos)
      << result.output;
  std::ofstream(spec) << R"({"terrain": {"dem_file": "/nonexistent/dem.tif"}})";
  const test::CommandResult missing = RunRidgeline("world " + spec.string() + " --out " + (dir / "out2").string());
  EXPECT_EQ(missing.exit_code, 65);
  EXPECT_NE(missing.output.find(spec.string() + ": /terrain/dem_file: /nonexistent/dem.tif: no such file"),
            std::string::npos)
      << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out2"));
  std::filesystem::remove_all(dir);
}

TEST(WorldCommandTest, GivenAMissionReachThenACampaignSpecBuildsItsRegionAndAWorldSpecItsExtentWithinTheOcTreesLimits) {
  // The carton campaign (x in [-2, 12] m, track from 0 to 9 m) with reach 1 m:
  // the exported heightfield covers the track's box grown by 1 m and the
  // margin, not the extent.
  const auto dir = TempDir("reach");
  std::filesystem::create_directories(dir);
  nlohmann::json campaign = ReadJsonFile(test::SourcePath("campaigns/specs/carton_box.json"));
  campaign["scenario"]["world"]["build"] = "mission_reach";
  campaign["scenario"]["world"]["reach_m"] = 1.0;
  std::ofstream(dir / "reach.json") << campaign.dump();
  const test::CommandResult built =
      RunRidgeline("world " + (dir / "reach.json").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(built.exit_code, 0) << built.output;
  const nlohmann::json heightfield = ReadJsonFile(dir / "out" / "world.json")["heightfield"];
  const double x0 = heightfield["origin_xy_m"][0].get<double>();
  const double resolution = heightfield["resolution_m"].get<double>();
  const double x1 = x0 + resolution * (heightfield["nx"].get<int>() - 1);
  EXPECT_GT(x0, -2.0 + 1e-9);
  EXPECT_LT(x0, -1.0);
  EXPECT_GT(x1, 10.0);
  EXPECT_LT(x1, 12.0 - 1e-9);
  // A bare world spec has no mission: its whole extent is built, and one
  // beyond the OcTree's key range (2 km at 5 cm voxels) is refused up front.
  std::ofstream(dir / "long.json") << R"({"build": "mission_reach", "x_range_m": [0, 2000], "y_range_m": [-2, 2]})";
  const test::CommandResult refused =
      RunRidgeline("world " + (dir / "long.json").string() + " --out " + (dir / "out2").string());
  EXPECT_EQ(refused.exit_code, 65);
  EXPECT_NE(refused.output.find("long.json: /x_range_m: expected |value| <= 1600 m (the OctoMap's key range"),
            std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out2"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridgeline
