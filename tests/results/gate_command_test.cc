// `ridgeline gate` and `ridgeline compare` end to end on synthetic campaign
// directories: exit codes, JUnit XML and Markdown.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign_directory.h"

namespace ridgeline::results {
namespace {

using testing::FreshDirectory;
using testing::Result;
using testing::WriteCampaign;

int RunRidgeline(const std::string& arguments) {
  const std::string command = std::string(RIDGELINE_BINARY) + " " + arguments + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// 60 flights of variant "v": minimum clearance 1.2 + k / 100 m, flight 0 crashed
/// when `one_crash`.
std::string Campaign(const std::string& name, bool one_crash) {
  std::string directory = FreshDirectory(name);
  WriteCampaign(directory, {"v"}, 60, 3, [&](const std::string&, int k) {
    return Result(1.2 + k / 100.0, one_crash && k == 0 ? "crashed" : "completed", nlohmann::json::array());
  });
  return directory;
}

void WriteGates(const std::string& path, const std::string& gates) { std::ofstream(path) << gates; }

TEST(GateCommandTest, GivenPassingGatesThenExitZeroAndJUnitWithoutFailures) {
  const std::string directory = Campaign("gate_pass", false);
  WriteGates(directory + "/gates.json", R"({"gates": [
      {"name": "crash rate", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05},
      {"name": "clearance p5", "metric": "min_clearance_m", "statistic": "p5", "comparison": ">=", "threshold": 1.0}]})");
  EXPECT_EQ(RunRidgeline("gate " + directory + " --gates " + directory + "/gates.json"), 0);
  const std::string junit = Read(directory + "/gates.junit.xml");
  EXPECT_NE(junit.find("tests=\"2\" failures=\"0\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("<testcase classname=\"ridgeline.synthetic.v\" name=\"crash rate\">"), std::string::npos);
  EXPECT_EQ(junit.find("<failure"), std::string::npos);
  EXPECT_EQ(junit.find("<skipped"), std::string::npos);
  EXPECT_NE(Read(directory + "/gates.md").find("| PASS | v | crash rate |"), std::string::npos);
}

TEST(GateCommandTest, GivenAFailingGateThenExitOneAndAJUnitFailure) {
  const std::string directory = Campaign("gate_fail", true);
  WriteGates(directory + "/gates.json", R"([
      {"name": "crash rate", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.01},
      {"name": "clearance p5", "metric": "min_clearance_m", "statistic": "p5", "comparison": ">=", "threshold": 1.0}])");
  EXPECT_EQ(RunRidgeline("gate " + directory + " --gates " + directory + "/gates.json"), 1);
  const std::string junit = Read(directory + "/gates.junit.xml");
  EXPECT_NE(junit.find("failures=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("<failure message=\"rate(crash) &lt;= 0.01"), std::string::npos) << junit;
}

TEST(GateCommandTest, GivenTooFewFlightsThenExitTwoAndSkippedWithFlightsNeeded) {
  const std::string directory = Campaign("gate_inconclusive", false);
  // 0 crashes in 60 flights bound the rate by 4.9%, not 1%: need ln(0.05) / ln(0.99) -> 299 flights.
  WriteGates(directory + "/gates.json", R"([
      {"name": "crash rate 1%", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.01}])");
  EXPECT_EQ(RunRidgeline("gate " + directory + " --gates " + directory + "/gates.json --junit " + directory + "/j.xml"),
            2);
  const std::string junit = Read(directory + "/j.xml");
  EXPECT_NE(junit.find("skipped=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("flights needed: 299"), std::string::npos) << junit;
}

TEST(GateCommandTest, GatesFromTheSpecAndInputErrors) {
  const std::string directory = FreshDirectory("gate_spec");
  WriteCampaign(
      directory, {"v"}, 5, 3, [](const std::string&, int) { return Result(1.5, "completed", nlohmann::json::array()); },
      {{"name", "synthetic"},
       {"gates", {{{"metric", "min_clearance_m"}, {"statistic", "p50"}, {"comparison", ">="}, {"threshold", 1.0}}}}});
  EXPECT_EQ(RunRidgeline("gate " + directory), 0);
  EXPECT_EQ(RunRidgeline("gate"), 64);
  EXPECT_EQ(RunRidgeline("gate " + directory + " --gates /nonexistent.json"), 65);
  EXPECT_EQ(RunRidgeline("gate /nonexistent_campaign_dir"), 65);
  WriteGates(directory + "/bad.json",
             R"([{"metric": "nope", "statistic": "mean", "comparison": "<=", "threshold": 1}])");
  EXPECT_EQ(RunRidgeline("gate " + directory + " --gates " + directory + "/bad.json"), 65);
}

/// The gates that pass on Campaign(name, false): a crash rate and a clearance quantile.
const char* const kPassingGates = R"({"gates": [
    {"name": "crash rate", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05},
    {"name": "clearance p5", "metric": "min_clearance_m", "statistic": "p5", "comparison": ">=", "threshold": 1.0}]})";

TEST(GateCommandTest, GivenEveryFlightAnInfrastructureErrorThenNoGatePassesAndTheNotFlownAreShown) {
  const std::string directory = FreshDirectory("gate_all_errored");
  WriteCampaign(directory, {"v"}, 50, 3,
                [](const std::string&, int) { return Result(1.5, "infrastructure_error", nlohmann::json::array()); });
  WriteGates(directory + "/gates.json", kPassingGates);
  const std::string command = "gate " + directory + " --gates " + directory + "/gates.json";
  EXPECT_EQ(RunRidgeline(command), 2);
  const std::string markdown = Read(directory + "/gates.md");
  EXPECT_EQ(markdown.find("| PASS |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("variant v: 50 declared flights did not fly"), std::string::npos) << markdown;
  const std::string json_path = directory + "/out.json";
  ASSERT_EQ(std::system((std::string(RIDGELINE_BINARY) + " " + command + " --json > " + json_path).c_str()) >> 8, 2);
  for (const nlohmann::json& gate : nlohmann::json::parse(Read(json_path))) {
    EXPECT_EQ(gate["verdict"], "INCONCLUSIVE") << gate;
    EXPECT_EQ(gate["flights"], 0) << gate;
    EXPECT_EQ(gate["not_flown"], 50) << gate;
  }
}

TEST(GateCommandTest, GivenOneErroredFlightAmongPassingOnesThenInconclusiveNeverPass) {
  // 59 completed flights and one infrastructure error: the 59 alone would
  // pass both gates (crash bound 4.95%), but a declared flight did not fly.
  const std::string directory = FreshDirectory("gate_one_errored");
  WriteCampaign(directory, {"v"}, 60, 3, [](const std::string&, int k) {
    return Result(1.2 + k / 100.0, k == 7 ? "infrastructure_error" : "completed", nlohmann::json::array());
  });
  WriteGates(directory + "/gates.json", kPassingGates);
  EXPECT_EQ(RunRidgeline("gate " + directory + " --gates " + directory + "/gates.json"), 2);
  const std::string markdown = Read(directory + "/gates.md");
  EXPECT_NE(markdown.find("| INCONCLUSIVE | v | crash rate |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("| INCONCLUSIVE | v | clearance p5 |"), std::string::npos) << markdown;
  EXPECT_NE(Read(directory + "/gates.junit.xml").find("1 of 60 declared flights did not fly"), std::string::npos);
}

TEST(GateCommandTest, GivenADeclaredFlightWithoutARecordThenNoGatePasses) {
  const std::string directory = Campaign("gate_missing_record", false);
  std::filesystem::remove(directory + "/flights/v/000042.json");
  WriteGates(directory + "/gates.json", kPassingGates);
  EXPECT_EQ(RunRidgeline("gate " + directory + " --gates " + directory + "/gates.json"), 2);
  EXPECT_NE(Read(directory + "/gates.md").find("variant v: 1 declared flights did not fly"), std::string::npos);
}

TEST(GateCommandTest, CompareRefusesCampaignsOfDifferentSeedsAndWritesBothFormats) {
  const std::string a = Campaign("compare_a", false);
  const std::string b = Campaign("compare_b", true);
  EXPECT_EQ(RunRidgeline("compare " + a + " " + b), 0);
  EXPECT_NE(Read(b + "/comparison.md").find("| crash | 59 | 0 | 1 | 0 | 1 |"), std::string::npos)
      << Read(b + "/comparison.md");
  EXPECT_TRUE(nlohmann::json::parse(Read(b + "/comparison.json")).is_array());
  const std::string c = FreshDirectory("compare_c");
  WriteCampaign(c, {"v"}, 60, 4,
                [](const std::string&, int) { return Result(1.5, "completed", nlohmann::json::array()); });
  EXPECT_EQ(RunRidgeline("compare " + a + " " + c), 65);
}

}  // namespace
}  // namespace ridgeline::results
