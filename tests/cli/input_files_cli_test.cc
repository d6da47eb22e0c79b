// The files a spec names, end to end through `ridgeline`: refused before the
// first flight when missing, truncated, unreadable or unusable; resolved
// against the spec's folder from any working directory; and covered by the
// records' world_hash and the manifest, so a changed file is refused by
// --resume, replay, merge and compare.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

using test::CommandResult;
using test::ReadFile;
using test::Ridgeline;
using test::TempPath;

/// An ESRI ASCII grid covering x in [-5, 15], y in [-5, 7] (1 m cells) whose
/// height rises `slope` m per column.
void WriteDem(const std::filesystem::path& path, double slope) {
  std::ofstream out(path);
  out << "ncols 20\nnrows 12\nxllcorner -5\nyllcorner -5\ncellsize 1\nNODATA_value -9999\n";
  for (int row = 0; row < 12; ++row) {
    for (int column = 0; column < 20; ++column) out << slope * column << (column + 1 < 20 ? " " : "\n");
  }
}

/// A two-variant, two-flight campaign over `terrain` (merged into the world's terrain).
nlohmann::json DemSpec(const nlohmann::json& terrain) {
  nlohmann::json spec = {
      {"name", "dem_inputs"},
      {"seed", 5},
      {"flights", 2},
      {"scenario",
       {{"world", {{"x_range_m", {-2.0, 12.0}}, {"y_range_m", {-3.0, 3.0}}, {"ceiling_m", 6.0}, {"terrain", terrain}}},
        {"mission",
         {{"start_xy_m", {0.0, 0.0}},
          {"heading_deg", 0.0},
          {"speed_m_s", 1.5},
          {"set_clearance_m", 1.5},
          {"duration_s", 3.0}}}}},
      {"variants", {{"pid", {{"gnc.height.controller", "pid"}}}, {"cascade", {{"gnc.height.controller", "cascade"}}}}}};
  return spec;
}

std::string WriteSpec(const std::filesystem::path& folder, const nlohmann::json& spec) {
  std::filesystem::create_directories(folder);
  std::string path = (folder / "spec.json").string();
  std::ofstream(path) << spec.dump(2);
  return path;
}

/// `arguments` run with the working directory `cwd`.
CommandResult RidgelineIn(const std::filesystem::path& cwd, const std::string& arguments) {
  return test::Run("cd " + cwd.string() + " && " + test::RidgelineBinary() + " " + arguments);
}

/// Every command that reads the spec refuses it with exit 65, the spec file,
/// the JSON path and `expected` in the message, and writes nothing.
void ExpectRefusedEverywhere(const std::string& spec, const std::filesystem::path& scratch,
                             const std::string& json_path, const std::string& expected) {
  const std::filesystem::path out = scratch / "out";
  for (const std::string& command :
       {"run " + spec + " --out " + out.string() + " --no-progress", "fly " + spec + " --variant pid",
        "validate " + spec, "world " + spec + " --out " + out.string()}) {
    const CommandResult result = Ridgeline(command);
    EXPECT_EQ(result.exit_code, 65) << command << "\n" << result.output;
    EXPECT_NE(result.output.find(spec + ": " + json_path + ": "), std::string::npos) << command << "\n"
                                                                                     << result.output;
    EXPECT_NE(result.output.find(expected), std::string::npos) << command << "\n" << result.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << command << " left " << out;
  }
}

TEST(InputFilesCliTest, GivenAMissingDemWhenAnyCommandReadsTheSpecThenRefusedUpFrontWithItsJsonPath) {
  const TempPath scratch("missing_dem");
  const std::string spec = WriteSpec(scratch.path() / "specs", DemSpec({{"dem_file", "absent.asc"}}));
  ExpectRefusedEverywhere(spec, scratch.path(), "/scenario/world/terrain/dem_file",
                          (scratch.path() / "specs" / "absent.asc").string() + ": no such file");
}

TEST(InputFilesCliTest, GivenATruncatedDemThenRefusedUpFront) {
  const TempPath scratch("truncated_dem");
  std::filesystem::create_directories(scratch.path() / "specs");
  WriteDem(scratch.path() / "specs" / "dem.asc", 0.01);
  std::string text = ReadFile(scratch.path() / "specs" / "dem.asc");
  std::ofstream(scratch.path() / "specs" / "dem.asc", std::ios::trunc) << text.substr(0, text.size() / 2);
  const std::string spec = WriteSpec(scratch.path() / "specs", DemSpec({{"dem_file", "dem.asc"}}));
  ExpectRefusedEverywhere(spec, scratch.path(), "/scenario/world/terrain/dem_file", "ESRI ASCII grid holds");
}

TEST(InputFilesCliTest, GivenADemThatIsADirectoryOrUnreadableThenRefusedUpFront) {
  const TempPath scratch("unreadable_dem");
  std::filesystem::create_directories(scratch.path() / "specs" / "folder.asc");
  const std::string folder_spec = WriteSpec(scratch.path() / "specs", DemSpec({{"dem_file", "folder.asc"}}));
  ExpectRefusedEverywhere(folder_spec, scratch.path(), "/scenario/world/terrain/dem_file", "not a regular file");
  if (::geteuid() == 0) GTEST_SKIP() << "root reads a file of mode 000";
  WriteDem(scratch.path() / "specs" / "locked.asc", 0.01);
  std::filesystem::permissions(scratch.path() / "specs" / "locked.asc", std::filesystem::perms::none);
  const std::string locked_spec =
      WriteSpec(scratch.path() / "locked_specs", DemSpec({{"dem_file", "../specs/locked.asc"}}));
  ExpectRefusedEverywhere(locked_spec, scratch.path(), "/scenario/world/terrain/dem_file", "cannot be read");
}

TEST(InputFilesCliTest, GivenAGeographicDemWhoseOriginIsNoPointOnTheGlobeThenRefusedUpFront) {
  const TempPath scratch("geographic_dem");
  std::filesystem::create_directories(scratch.path() / "specs");
  WriteDem(scratch.path() / "specs" / "dem.asc", 0.01);
  std::ofstream(scratch.path() / "specs" / "dem.prj")
      << R"(GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]])";
  // A geographic DEM is reprojected (DemRasterGeographicTest); latitude 95 cannot be.
  const std::string spec =
      WriteSpec(scratch.path() / "specs", DemSpec({{"dem_file", "dem.asc"}, {"dem_origin_xy", {0.0, 95.0}}}));
  ExpectRefusedEverywhere(spec, scratch.path(), "/scenario/world/terrain/dem_file", "is not a point on the globe");
}

TEST(InputFilesCliTest, GivenATruncatedOrMissingOctomapThenRefusedUpFront) {
  const TempPath scratch("truncated_bt");
  std::filesystem::create_directories(scratch.path() / "specs");
  WriteDem(scratch.path() / "specs" / "dem.asc", 0.01);
  const std::string dem_spec = WriteSpec(scratch.path() / "specs", DemSpec({{"dem_file", "dem.asc"}}));
  const CommandResult exported = Ridgeline("world " + dem_spec + " --out " + (scratch.path() / "world").string());
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const std::string bt = ReadFile(scratch.path() / "world" / "map.bt");
  std::ofstream(scratch.path() / "specs" / "scan.bt", std::ios::binary) << bt.substr(0, bt.size() / 2);
  const std::string spec = WriteSpec(scratch.path() / "specs", DemSpec({{"octomap_file", "scan.bt"}}));
  ExpectRefusedEverywhere(spec, scratch.path(), "/scenario/world/terrain/octomap_file", "scan.bt");
  std::filesystem::remove(scratch.path() / "specs" / "scan.bt");
  ExpectRefusedEverywhere(spec, scratch.path(), "/scenario/world/terrain/octomap_file", "scan.bt: no such file");
}

TEST(InputFilesCliTest, GivenAMissingOrTruncatedDispersionCsvThenRefusedUpFront) {
  const TempPath scratch("missing_csv");
  std::filesystem::create_directories(scratch.path() / "specs");
  nlohmann::json document = DemSpec(nlohmann::json::object());
  document["dispersions"] = {
      {"mission.heading_deg", {{"kind", "csv"}, {"file", "headings.csv"}, {"column", "heading_deg"}}}};
  const std::string spec = WriteSpec(scratch.path() / "specs", document);
  ExpectRefusedEverywhere(spec, scratch.path(), "/dispersions/mission.heading_deg/file", "headings.csv");
  std::ofstream(scratch.path() / "specs" / "headings.csv") << "index,heading_deg\n0,1.5\n1,";
  ExpectRefusedEverywhere(spec, scratch.path(), "/dispersions/mission.heading_deg/column",
                          "headings.csv:3: expected a number in column \"heading_deg\", found \"\"");
}

TEST(InputFilesCliTest, GivenRelativeFilesThenEveryCommandWorksFromAnyDirectoryAndAgrees) {
  const TempPath scratch("relative");
  std::filesystem::create_directories(scratch.path() / "specs" / "terrain");
  std::filesystem::create_directories(scratch.path() / "elsewhere");
  WriteDem(scratch.path() / "specs" / "terrain" / "dem.asc", 0.02);
  std::ofstream(scratch.path() / "specs" / "headings.csv") << "index,heading_deg\n0,0.0\n1,1.0\n";
  nlohmann::json document = DemSpec({{"dem_file", "terrain/dem.asc"}});
  document["dispersions"] = {
      {"mission.heading_deg", {{"kind", "csv"}, {"file", "headings.csv"}, {"column", "heading_deg"}}}};
  WriteSpec(scratch.path() / "specs", document);
  const std::string out = (scratch.path() / "out").string();
  // The spec named relative to the working directory, the folder of neither file.
  const CommandResult run = RidgelineIn(scratch.path(), "run specs/spec.json --out " + out + " --no-progress");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const CommandResult fly =
      RidgelineIn(scratch.path() / "elsewhere", "fly ../specs/spec.json --variant pid --flight 1 --json");
  ASSERT_EQ(fly.exit_code, 0) << fly.output;
  const nlohmann::json record = nlohmann::json::parse(ReadFile(scratch.path() / "out/flights/pid/000001.json"));
  EXPECT_EQ(nlohmann::json::parse(fly.output)["min_clearance_m"], record["result"]["min_clearance_m"]);
  const CommandResult replay = RidgelineIn("/", "replay " + out + " --variant cascade --flight 0");
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("identical to the record"), std::string::npos) << replay.output;
  const CommandResult report = RidgelineIn("/", "report " + out + " --worst 1");
  EXPECT_EQ(report.exit_code, 0) << report.output;
  const nlohmann::json manifest = nlohmann::json::parse(ReadFile(scratch.path() / "out/manifest.json"));
  ASSERT_EQ(manifest["inputs"].size(), 2u) << manifest["inputs"];
  EXPECT_EQ(manifest["inputs"][0]["path"], "/scenario/world/terrain/dem_file");
  EXPECT_EQ(manifest["inputs"][1]["path"], "/dispersions/mission.heading_deg/file");
}

TEST(InputFilesCliTest, GivenADifferentDemUnderTheSameNameThenWorldHashDiffersAndResumeReplayMergeCompareRefuse) {
  const TempPath scratch("changed_dem");
  std::filesystem::create_directories(scratch.path() / "specs");
  const std::filesystem::path dem = scratch.path() / "specs" / "dem.asc";
  WriteDem(dem, 0.01);
  const std::string spec = WriteSpec(scratch.path() / "specs", DemSpec({{"dem_file", "dem.asc"}}));
  const std::string before = (scratch.path() / "before").string();
  const std::string shard0 = (scratch.path() / "shard0").string();
  ASSERT_EQ(Ridgeline("run " + spec + " --out " + before + " --no-progress").exit_code, 0);
  ASSERT_EQ(Ridgeline("run " + spec + " --out " + shard0 + " --shard 0/2 --no-progress").exit_code, 0);
  WriteDem(dem, 0.03);  // same name, other heights
  const std::string after = (scratch.path() / "after").string();
  const std::string shard1 = (scratch.path() / "shard1").string();
  ASSERT_EQ(Ridgeline("run " + spec + " --out " + after + " --no-progress").exit_code, 0);
  ASSERT_EQ(Ridgeline("run " + spec + " --out " + shard1 + " --shard 1/2 --no-progress").exit_code, 0);

  const auto world_hash = [](const std::string& directory) {
    return nlohmann::json::parse(ReadFile(directory + "/flights/pid/000000.json"))["world_hash"].get<std::string>();
  };
  EXPECT_NE(world_hash(before), world_hash(after));

  std::filesystem::remove(before + "/flights/pid/000001.json");
  const CommandResult resume = Ridgeline("run " + spec + " --out " + before + " --resume --no-progress");
  EXPECT_EQ(resume.exit_code, 65) << resume.output;
  EXPECT_NE(resume.output.find("/scenario/world/terrain/dem_file: " + dem.string() + " changed since the run"),
            std::string::npos)
      << resume.output;
  EXPECT_FALSE(std::filesystem::exists(before + "/flights/pid/000001.json"));

  const CommandResult replay = Ridgeline("replay " + before + " --variant pid --flight 0");
  EXPECT_EQ(replay.exit_code, 65) << replay.output;
  EXPECT_NE(replay.output.find("changed since the run"), std::string::npos) << replay.output;

  const CommandResult merge =
      Ridgeline("merge " + shard0 + " " + shard1 + " --out " + (scratch.path() / "merged").string());
  EXPECT_EQ(merge.exit_code, 65) << merge.output;
  EXPECT_NE(merge.output.find("/scenario/world/terrain/dem_file"), std::string::npos) << merge.output;
  EXPECT_FALSE(std::filesystem::exists(scratch.path() / "merged"));

  const CommandResult compare = Ridgeline("compare " + before + " " + after);
  EXPECT_EQ(compare.exit_code, 65) << compare.output;
  EXPECT_NE(compare.output.find("input files of different contents"), std::string::npos) << compare.output;
}

}  // namespace
}  // namespace ridgeline
