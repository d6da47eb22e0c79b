// `ridgeline world` on the shipped DEM and scan campaigns: the geographic DEM
// is reprojected, the scan's holes are filled and their fraction reported in
// world.json; a scan with more holes than its spec allows is refused (exit
// 65) naming the spec, the JSON path, the scan and the fraction.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  auto path = std::filesystem::temp_directory_path() /
              ("ridgeline_terrain_files_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path;
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// `ridgeline world SPEC --out OUT`, run in the spec's folder (the data paths are relative to it).
test::CommandResult World(const std::string& spec, const std::filesystem::path& out) {
  return test::Run("cd " + std::filesystem::path(spec).parent_path().string() + " && " + test::RidgelineBinary() +
                   " world " + spec + " --out " + out.string());
}

TEST(WorldTerrainFilesTest, GivenTheShippedScanThenItsHolesAreFilledAndTheFilledFractionIsInWorldJson) {
  const auto out = TempDir("yard");
  const test::CommandResult result = World(test::SourcePath("campaigns/specs/scanned_yard.json"), out);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json record = ReadJsonFile(out / "world.json");
  ASSERT_TRUE(record.contains("scan")) << record.dump(2);
  const nlohmann::json& scan = record["scan"];
  // 341 x 61 nodes; scripts/make-example-terrain.py removed 3 % of the columns.
  EXPECT_EQ(scan.at("nodes").get<std::size_t>(), 341u * 61u);
  EXPECT_GT(scan.at("filled_fraction").get<double>(), 0.02);
  EXPECT_LT(scan.at("filled_fraction").get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(scan.at("filled_fraction").get<double>(),
                   scan.at("filled_nodes").get<double>() / scan.at("nodes").get<double>());
  EXPECT_DOUBLE_EQ(scan.at("max_hole_fraction").get<double>(), 0.05);
  std::filesystem::remove_all(out);
}

TEST(WorldTerrainFilesTest, GivenTheShippedGeographicDemThenItIsReprojectedToTheLocalTransverseMercator) {
  const auto out = TempDir("hillside");
  const test::CommandResult result = World(test::SourcePath("campaigns/specs/dem_hillside.json"), out);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json record = ReadJsonFile(out / "world.json");
  ASSERT_TRUE(record.contains("dem")) << record.dump(2);
  EXPECT_TRUE(record["dem"].at("reprojected").get<bool>());
  const std::string crs = record["dem"].at("local_crs").get<std::string>();
  EXPECT_NE(crs.find("+proj=tmerc +lat_0=46.52 +lon_0=6.63 +k=1 +x_0=0 +y_0=0"), std::string::npos) << crs;
  // The hills (about 2 m of relief over the 44 m corridor) are there.
  const double relief =
      record["heightfield"].at("max_height_m").get<double>() - record["heightfield"].at("min_height_m").get<double>();
  EXPECT_GT(relief, 1.0);
  EXPECT_LT(relief, 6.0);
  std::filesystem::remove_all(out);
}

TEST(WorldTerrainFilesTest, GivenAScanWithMoreHolesThanTheSpecAllowsThenRefusedWithSpecPathScanAndFraction) {
  const auto dir = TempDir("strict");
  std::filesystem::create_directories(dir);
  nlohmann::json spec = ReadJsonFile(test::SourcePath("campaigns/specs/scanned_yard.json"));
  const std::string scan = test::SourcePath("campaigns/specs/data/yard_scan.bt");
  spec["scenario"]["world"]["terrain"]["octomap_file"] = scan;
  spec["scenario"]["world"]["terrain"]["octomap_max_hole_fraction"] = 0.01;
  const auto spec_path = dir / "strict.json";
  std::ofstream(spec_path) << spec.dump(2);
  const test::CommandResult result =
      test::Ridgeline("world " + spec_path.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(result.exit_code, 65) << result.output;
  EXPECT_NE(result.output.find(spec_path.string() + ": /scenario/world/terrain/octomap_file: OctoMap " + scan + ": "),
            std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("heightfield nodes (fraction 0.0"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("more than terrain/octomap_max_hole_fraction = 0.01"), std::string::npos)
      << result.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridgeline
