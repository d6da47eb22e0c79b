// End-to-end tests of the `ridgeline` executable.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

test::CommandResult RunRidgeline(const std::string& arguments) { return test::Ridgeline(arguments); }

std::filesystem::path TempDir(const std::string& name) {
  auto path =
      std::filesystem::temp_directory_path() / ("ridgeline_cli_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  return path;
}

const std::string kCarton = test::SourcePath("campaigns/specs/carton_box.json");

TEST(RidgelineCliTest, FlyJsonPrintsEventsWithAdjustmentTimesAndNoCrash) {
  const test::CommandResult result = RunRidgeline("fly " + kCarton + " --variant cascade --seed 7 --json");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json summary = nlohmann::json::parse(result.output);
  EXPECT_FALSE(summary["crashed"].get<bool>());
  ASSERT_EQ(summary["events"].size(), 2u);
  EXPECT_EQ(summary["events"][0]["kind"], "step_up");
  EXPECT_EQ(summary["events"][1]["kind"], "step_down");
  EXPECT_TRUE(summary["events"][0]["adjustment_time_s"].is_number());
  EXPECT_GT(summary["min_clearance_m"].get<double>(), 1.0);
}

TEST(RidgelineCliTest, FlyTraceHoldsOneRowPerPhysicsStep) {
  const auto dir = TempDir("trace");
  std::filesystem::create_directories(dir);
  const std::string trace = (dir / "trace.csv").string();
  const test::CommandResult result = RunRidgeline("fly " + kCarton + " --variant pid --trace " + trace);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream file(trace);
  std::string header;
  std::getline(file, header);
  EXPECT_NE(header.find("clearance_true_m"), std::string::npos);
  EXPECT_NE(header.find("range_measured_m"), std::string::npos);
  EXPECT_NE(header.find("motor_4_rad_s"), std::string::npos);
  int rows = 0;
  for (std::string line; std::getline(file, line);) ++rows;
  EXPECT_EQ(rows, 18001);  // 18 s at 1 kHz, both ends included
  std::filesystem::remove_all(dir);
}

TEST(RidgelineCliTest, RunWritesOneRecordPerFlightAndSummaryIdenticalForOneAndTwoThreads) {
  const auto one = TempDir("run1"), two = TempDir("run2");
  ASSERT_EQ(RunRidgeline("run " + kCarton + " --out " + one.string() + " --threads 1 --flights 3").exit_code, 0);
  ASSERT_EQ(RunRidgeline("run " + kCarton + " --out " + two.string() + " --threads 2 --flights 3").exit_code, 0);
  for (const std::string variant : {"pid", "cascade"}) {
    for (const std::string record : {"000000.json", "000001.json", "000002.json"}) {
      const auto relative = std::filesystem::path("flights") / variant / record;
      ASSERT_TRUE(std::filesystem::exists(one / relative)) << relative;
      std::ifstream a(one / relative), b(two / relative);
      const std::string text_a((std::istreambuf_iterator<char>(a)), {}),
          text_b((std::istreambuf_iterator<char>(b)), {});
      EXPECT_EQ(text_a, text_b) << relative;
    }
  }
  std::ifstream a(one / "summary.json"), b(two / "summary.json");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(a)), {}), std::string((std::istreambuf_iterator<char>(b)), {}));
  EXPECT_TRUE(std::filesystem::exists(one / "manifest.json"));
  std::filesystem::remove_all(one);
  std::filesystem::remove_all(two);
}

TEST(RidgelineCliTest, GivenBadSpecWhenRunningThenRefusedWithPathAndNothingIsWritten) {
  const auto dir = TempDir("bad");
  const auto spec_dir = TempDir("badspec");
  std::filesystem::create_directories(spec_dir);
  nlohmann::json spec = nlohmann::json::parse(std::ifstream(kCarton));
  spec["scenario"]["mission"]["speed_m_s"] = "fast";
  const std::string spec_path = (spec_dir / "spec.json").string();
  std::ofstream(spec_path) << spec.dump();
  const test::CommandResult result = RunRidgeline("run " + spec_path + " --out " + dir.string());
  EXPECT_EQ(result.exit_code, 65);
  EXPECT_NE(result.output.find(spec_path + ": /scenario/mission/speed_m_s: expected a number, found string \"fast\""),
            std::string::npos)
      << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir));
  std::filesystem::remove_all(spec_dir);
}

TEST(RidgelineCliTest, GivenNonEmptyOutputDirectoryThenRunRefusesWithoutForce) {
  const auto dir = TempDir("nonempty");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "precious";
  const test::CommandResult result = RunRidgeline("run " + kCarton + " --out " + dir.string() + " --flights 1");
  EXPECT_EQ(result.exit_code, 73);
  EXPECT_NE(result.output.find("not empty"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "flights"));
  std::filesystem::remove_all(dir);
}

TEST(RidgelineCliTest, UsageErrorsExitWithSixtyFour) {
  EXPECT_EQ(RunRidgeline("fly " + kCarton).exit_code, 64);  // two variants, none chosen
  EXPECT_EQ(RunRidgeline("fly " + kCarton + " --variant nope").exit_code, 64);
  EXPECT_EQ(RunRidgeline("run " + kCarton).exit_code, 64);  // no --out
  EXPECT_EQ(RunRidgeline("frobnicate").exit_code, 64);
  EXPECT_EQ(RunRidgeline("validate " + kCarton).exit_code, 0);
}

}  // namespace
}  // namespace ridgeline
