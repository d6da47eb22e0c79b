// `ridgeline validate` reads the OctoMap scans a spec names, as a flight would:
// an empty, missing or unreadable .bt is refused (exit 65) naming the spec
// file, the JSON path of the octomap_file and the scan, not accepted to fail
// every flight later.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

using test::Ridgeline;
using test::TempPath;

/// The small campaign with its terrain read from `octomap_file`.
std::filesystem::path WriteSpec(const std::filesystem::path& directory, const std::string& octomap_file,
                                bool in_variant) {
  std::ifstream in(test::SmallCampaign());
  nlohmann::json spec = nlohmann::json::parse(in);
  spec.erase("dispersions");
  if (in_variant) {
    spec["variants"]["pid"]["world.terrain.octomap_file"] = octomap_file;
  } else {
    spec["scenario"]["world"]["terrain"]["octomap_file"] = octomap_file;
  }
  std::filesystem::path path = directory / "spec.json";
  std::ofstream(path) << spec.dump(2);
  return path;
}

TEST(ValidateCommandTest, GivenAnEmptyOrMissingBtFileThenValidateRefusesItNamingTheFileAndJsonPath) {
  const TempPath directory("validate_bt");
  std::filesystem::create_directories(directory.path());
  const std::string empty = (directory.path() / "empty.bt").string();
  std::ofstream(empty).close();
  const std::filesystem::path spec = WriteSpec(directory.path(), empty, false);
  const auto refused = Ridgeline("validate " + spec.string());
  EXPECT_EQ(refused.exit_code, 65) << refused.output;
  EXPECT_NE(refused.output.find(spec.string() + ": /scenario/world/terrain/octomap_file: "), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("empty.bt"), std::string::npos) << refused.output;
  EXPECT_EQ(refused.output.find("valid campaign"), std::string::npos) << refused.output;

  const std::string missing = (directory.path() / "missing.bt").string();
  const auto in_variant = Ridgeline("validate " + WriteSpec(directory.path(), missing, true).string());
  EXPECT_EQ(in_variant.exit_code, 65) << in_variant.output;
  EXPECT_NE(in_variant.output.find("/variants/pid/world.terrain.octomap_file: " + missing), std::string::npos)
      << in_variant.output;
}

TEST(ValidateCommandTest, GivenAnExportedBtFileThenValidateAcceptsTheSpec) {
  const TempPath directory("validate_bt_good");
  const std::string world_dir = (directory.path() / "world").string();
  const auto exported =
      Ridgeline("world " + test::SourcePath("tests/world/data/rough_corridor.json") + " --out " + world_dir);
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const auto accepted = Ridgeline("validate " + WriteSpec(directory.path(), world_dir + "/map.bt", false).string());
  EXPECT_EQ(accepted.exit_code, 0) << accepted.output;
  EXPECT_NE(accepted.output.find("valid campaign"), std::string::npos) << accepted.output;
}

}  // namespace
}  // namespace ridgeline
