// `ridgeline sensitivity DIR` on a small saltelli campaign flown for real.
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

/// The small campaign with two dispersions under `design` and `flights` flights.
std::string WriteSpec(const std::filesystem::path& directory, const std::string& design, int flights) {
  std::ifstream in(test::SmallCampaign());
  nlohmann::json spec = nlohmann::json::parse(in);
  const nlohmann::json dispersions = spec["dispersions"];
  spec["dispersions"] = {{"mission.speed_m_s", dispersions["mission.speed_m_s"]},
                         {"mission.set_clearance_m", dispersions["mission.set_clearance_m"]}};
  spec["design"] = design;
  spec["flights"] = flights;
  spec["variants"].erase("pid");
  const std::filesystem::path path = directory / (design + ".json");
  std::ofstream(path) << spec.dump(2);
  return path.string();
}

TEST(SensitivityCommandTest, WritesSensitivityJsonWithEveryColumnAndRefusesARandomDesign) {
  const TempPath directory("sensitivity_cli");
  std::filesystem::create_directories(directory.path());
  const std::string out = (directory.path() / "saltelli_out").string();
  // Two dispersions: blocks of 4 flights (A, B, A_B^1, A_B^2), 4 rows.
  const auto run =
      Ridgeline("run " + WriteSpec(directory.path(), "saltelli", 16) + " --out " + out + " --threads 1 --no-progress");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto sensitivity = Ridgeline("sensitivity " + out + " --bootstrap 50");
  ASSERT_EQ(sensitivity.exit_code, 0) << sensitivity.output;
  EXPECT_NE(sensitivity.output.find("variant cascade: 16 flights, not flown 0"), std::string::npos)
      << sensitivity.output;
  std::ifstream file(out + "/sensitivity.json");
  ASSERT_TRUE(file) << "no sensitivity.json";
  const nlohmann::json analysis = nlohmann::json::parse(file);
  EXPECT_EQ(analysis["design"], "saltelli");
  EXPECT_EQ(analysis["factors"], nlohmann::json::array({"mission.set_clearance_m", "mission.speed_m_s"}));
  bool clearance = false;
  for (const nlohmann::json& output : analysis["variants"][0]["outputs"]) {
    if (output["name"] == "min_clearance_m") {
      clearance = true;
      ASSERT_EQ(output["status"], "ok") << output.dump();
      EXPECT_EQ(output["indices"].size(), 2U);
    }
  }
  EXPECT_TRUE(clearance);
  const auto json = Ridgeline("sensitivity " + out + " --json --bootstrap 50");
  EXPECT_EQ(nlohmann::json::parse(json.output), analysis);

  const std::string random_out = (directory.path() / "random_out").string();
  ASSERT_EQ(Ridgeline("run " + WriteSpec(directory.path(), "random", 2) + " --out " + random_out +
                      " --threads 1 --no-progress")
                .exit_code,
            0);
  const auto refused = Ridgeline("sensitivity " + random_out);
  EXPECT_EQ(refused.exit_code, 65) << refused.output;
  EXPECT_NE(refused.output.find("design random; sensitivity needs design saltelli"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(random_out + "/sensitivity.json"));
}

}  // namespace
}  // namespace ridgeline
