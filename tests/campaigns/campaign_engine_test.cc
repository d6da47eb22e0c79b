// End-to-end tests of the campaign engine through the `ridgeline` binary:
// thread counts, shards + merge, kill + resume, replay, dry run, refusals.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "results/flight_record.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

using test::Spawn;

using test::Ridgeline;
using test::SmallCampaign;
using test::TempPath;
using test::TreeDifference;

std::string RunSmall(const std::string& out, const std::string& extra) {
  const auto result = Ridgeline("run " + SmallCampaign() + " --out " + out + " " + extra);
  return result.exit_code == 0 ? "" : "exit " + std::to_string(result.exit_code) + ": " + result.output;
}

int CountRecords(const std::filesystem::path& root) {
  int count = 0;
  std::error_code error;
  if (!std::filesystem::exists(root / "flights", error)) return 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root / "flights", error)) {
    count += entry.is_regular_file() && results::ParseRecordFileName(entry.path().filename().string()).has_value();
  }
  return count;
}

/// Waits until `root` holds at least `records` records (or the child ended); returns the child's status if it ended.
bool WaitForRecords(pid_t child, const std::filesystem::path& root, int records) {
  for (int i = 0; i < 20000; ++i) {
    if (CountRecords(root) >= records) return true;
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

TEST(CampaignEngineTest, SameFilesForOneTwoAndEightThreads) {
  const TempPath one("threads1"), two("threads2"), eight("threads8");
  ASSERT_EQ(RunSmall(one.str(), "--threads 1"), "");
  ASSERT_EQ(RunSmall(two.str(), "--threads 2"), "");
  ASSERT_EQ(RunSmall(eight.str(), "--threads 8"), "");
  EXPECT_EQ(test::TreeContents(one.path()).size(), 2u + 14u);  // manifest, summary, 2 x 7 records
  EXPECT_EQ(TreeDifference(one.path(), two.path()), "");
  EXPECT_EQ(TreeDifference(one.path(), eight.path()), "");
}

TEST(CampaignEngineTest, ShardSplitsOfOneThreeAndSevenMergeToTheUnshardedRun) {
  const TempPath whole("whole"), merged1("merged1"), merged3("merged3"), merged7("merged7");
  ASSERT_EQ(RunSmall(whole.str(), "--threads 2"), "");
  for (const int count : {1, 3, 7}) {
    std::vector<std::unique_ptr<TempPath>> shards;
    std::string directories;
    for (int index = 0; index < count; ++index) {
      shards.push_back(std::make_unique<TempPath>("shard" + std::to_string(index) + "of" + std::to_string(count)));
      ASSERT_EQ(
          RunSmall(shards.back()->str(), "--threads 2 --shard " + std::to_string(index) + "/" + std::to_string(count)),
          "");
      directories += " " + shards.back()->str();
    }
    const TempPath& merged = count == 1 ? merged1 : count == 3 ? merged3 : merged7;
    const auto result = Ridgeline("merge" + directories + " --out " + merged.str());
    ASSERT_EQ(result.exit_code, 0) << result.output;
    EXPECT_EQ(TreeDifference(whole.path(), merged.path()), "") << count << " shards";
  }
}

TEST(CampaignEngineTest, ShardIndexFromSlurmEnvironmentSelectsTheSameSubsetAsTheFlag) {
  const TempPath by_flag("slurm_flag"), by_environment("slurm_env");
  ASSERT_EQ(RunSmall(by_flag.str(), "--shard 1/3"), "");
  const auto result = test::Run("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 " +
                                test::RidgelineBinary() + " run " + SmallCampaign() + " --out " + by_environment.str());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(TreeDifference(by_flag.path(), by_environment.path()), "");
  EXPECT_EQ(CountRecords(by_flag.path()), 2 * 2);  // flights 1 and 4 of 0..6, two variants
}

TEST(CampaignEngineTest, MergeRefusesMissingAndDuplicatedFlightsAndDifferentSpecs) {
  const TempPath shard0("m_shard0"), shard1("m_shard1"), other("m_other"), out("m_out");
  ASSERT_EQ(RunSmall(shard0.str(), "--shard 0/2"), "");
  ASSERT_EQ(RunSmall(shard1.str(), "--shard 1/2"), "");
  auto missing = Ridgeline("merge " + shard0.str() + " --out " + out.str());
  EXPECT_EQ(missing.exit_code, 65);
  EXPECT_NE(missing.output.find("6 flight(s) missing: cascade/1 cascade/3 cascade/5 pid/1"), std::string::npos)
      << missing.output;
  auto twice = Ridgeline("merge " + shard0.str() + " " + shard1.str() + " " + shard0.str() + " --out " + out.str());
  EXPECT_EQ(twice.exit_code, 65);
  EXPECT_NE(twice.output.find("present twice: cascade/0"), std::string::npos) << twice.output;
  ASSERT_EQ(RunSmall(other.str(), "--shard 1/2 --flights 5"), "");
  auto different = Ridgeline("merge " + shard0.str() + " " + other.str() + " --out " + out.str());
  EXPECT_EQ(different.exit_code, 65);
  EXPECT_NE(different.output.find("a different campaign"), std::string::npos) << different.output;
  EXPECT_FALSE(std::filesystem::exists(out.path()));
}

TEST(CampaignEngineTest, GivenRunKilledThenInterruptedWhenResumedThenFilesEqualAnUninterruptedRun) {
  const TempPath reference("resume_reference"), resumed("resume_resumed");
  ASSERT_EQ(RunSmall(reference.str(), "--threads 2 --flights 20"), "");
  const std::vector<std::string> args = {"run", SmallCampaign(), "--out", resumed.str(), "--threads",
                                         "1",   "--flights",     "20"};
  // Given a run killed with SIGKILL after a few flights,
  const pid_t killed = Spawn(args);
  ASSERT_TRUE(WaitForRecords(killed, resumed.path(), 3)) << "run ended before it could be killed";
  ::kill(killed, SIGKILL);
  int status = 0;
  ::waitpid(killed, &status, 0);
  const int after_kill = CountRecords(resumed.path());
  ASSERT_LT(after_kill, 40);
  EXPECT_FALSE(std::filesystem::exists(resumed.path() / "summary.json"));
  // and a resumed run stopped with SIGINT (Ctrl-C) after a few more,
  std::vector<std::string> resume_args = args;
  resume_args.emplace_back("--resume");
  const pid_t interrupted = Spawn(resume_args);
  ASSERT_TRUE(WaitForRecords(interrupted, resumed.path(), after_kill + 3))
      << "run ended before it could be interrupted";
  ::kill(interrupted, SIGINT);
  ::waitpid(interrupted, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_GE(CountRecords(resumed.path()), after_kill + 3);  // finished flights kept
  // when resumed to the end,
  const auto result =
      Ridgeline("run " + SmallCampaign() + " --out " + resumed.str() + " --threads 2 --flights 20 --resume");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("kept from before"), std::string::npos) << result.output;
  // then every file equals the uninterrupted run's, byte for byte (no temporaries left).
  EXPECT_EQ(TreeDifference(reference.path(), resumed.path()), "");
}

TEST(CampaignEngineTest,
     GivenARunKilledWhileWritingItsManifestWhenResumedThenItStartsAfreshAndEqualsAnUninterruptedRun) {
  const TempPath reference("manifest_kill_reference"), killed("manifest_kill_resumed");
  ASSERT_EQ(RunSmall(reference.str(), "--flights 3"), "");
  // Given the directory a SIGKILL during the manifest's atomic write leaves: a
  // part-written temporary and nothing else,
  const std::string manifest = test::ReadFile(reference.path() / "manifest.json");
  std::filesystem::create_directories(killed.path());
  std::ofstream(killed.path() / "manifest.json.tmp.4242") << manifest.substr(0, manifest.size() / 2);
  // when resumed,
  const auto result = Ridgeline("run " + SmallCampaign() + " --out " + killed.str() + " --flights 3 --resume");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // then it flies every flight and every file equals the uninterrupted run's (the temporary gone).
  EXPECT_NE(result.output.find(": 6 flights flown (2 variants x 3 flights)"), std::string::npos) << result.output;
  EXPECT_EQ(TreeDifference(reference.path(), killed.path()), "");
}

TEST(CampaignEngineTest, GivenACorruptRecordWhenResumedThenItIsFlownAgainAndTheRunEqualsTheReference) {
  const TempPath reference("corrupt_reference"), damaged("corrupt_damaged");
  ASSERT_EQ(RunSmall(reference.str(), "--flights 3"), "");
  ASSERT_EQ(RunSmall(damaged.str(), "--flights 3"), "");
  const auto record = damaged.path() / "flights/pid/000001.json";
  std::string text = test::ReadFile(record);
  text.replace(text.find("\"completed\""), 11, "\"crashed\"  ");
  std::ofstream(record, std::ios::trunc) << text;
  std::filesystem::remove(damaged.path() / "summary.json");
  const auto result = Ridgeline("run " + SmallCampaign() + " --out " + damaged.str() + " --flights 3 --resume");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("1 flights flown, 5 kept from before"), std::string::npos) << result.output;
  EXPECT_EQ(TreeDifference(reference.path(), damaged.path()), "");
}

// A record copied under another flight's name verifies (its checksum covers
// its content, not its name) but is not that flight's: resume flies it again.
TEST(CampaignEngineTest, GivenARecordCopiedUnderAnotherIndexWhenResumedThenThatFlightIsFlownAgain) {
  const TempPath reference("copied_reference"), copied("copied_copied");
  ASSERT_EQ(RunSmall(reference.str(), "--flights 2 --variants pid"), "");
  ASSERT_EQ(RunSmall(copied.str(), "--flights 2 --variants pid"), "");
  std::filesystem::copy_file(copied.path() / "flights/pid/000000.json", copied.path() / "flights/pid/000001.json",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove(copied.path() / "summary.json");
  const auto result =
      Ridgeline("run " + SmallCampaign() + " --out " + copied.str() + " --flights 2 --variants pid --resume");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("1 flights flown, 1 kept from before"), std::string::npos) << result.output;
  EXPECT_EQ(TreeDifference(reference.path(), copied.path()), "");
}

TEST(CampaignEngineTest, InvalidDrawnScenariosAreRecordedAsInfrastructureErrorsAndTheRunSaysSoFirstAndFails) {
  const TempPath specs("infra_spec"), out("infra_out");
  std::filesystem::create_directories(specs.path());
  nlohmann::json spec = nlohmann::json::parse(test::ReadFile(SmallCampaign()));
  spec["dispersions"].erase("mission.heading_deg");
  spec["dispersions"]["mission.speed_m_s"] = {
      {"kind", "uniform"}, {"low", -1.0}, {"high", 2.0}};  // a third are negative
  const std::string path = (specs.path() / "spec.json").string();
  std::ofstream(path) << spec.dump(2);
  const auto validate = Ridgeline("validate " + path);
  EXPECT_EQ(validate.exit_code, 0) << validate.output;
  EXPECT_NE(validate.output.find("warning: "), std::string::npos) << validate.output;
  const auto result = Ridgeline("run " + path + " --out " + out.str() + " --flights 12 --variants pid");
  // A flight that did not fly is no evidence: the run fails, and its summary line says so first.
  ASSERT_EQ(result.exit_code, 70) << result.output;
  EXPECT_TRUE(std::regex_search(result.output, std::regex("(^|\n)campaign small: [1-9][0-9]* flights did not fly "
                                                          "\\(infrastructure errors")))
      << result.output;
  const nlohmann::json summary = nlohmann::json::parse(test::ReadFile(out.path() / "summary.json"));
  const nlohmann::json& pid = summary["variants"]["pid"];
  EXPECT_EQ(pid["flights"], 12);
  EXPECT_GT(pid["infrastructure_errors"].get<int>(), 0);
  EXPECT_EQ(pid["infrastructure_errors"].get<int>() + pid["completed"].get<int>() + pid["crashed"].get<int>() +
                pid["diverged"].get<int>(),
            12);
  EXPECT_NE(result.output.find("progress: 12/12 flights"), std::string::npos)
      << result.output;  // plain lines off a terminal
}

TEST(CampaignEngineTest, ResumeRefusesADirectoryOfADifferentRun) {
  const TempPath out("resume_other");
  ASSERT_EQ(RunSmall(out.str(), "--flights 2"), "");
  const auto result = Ridgeline("run " + SmallCampaign() + " --out " + out.str() + " --flights 3 --resume");
  EXPECT_EQ(result.exit_code, 73);
  EXPECT_NE(result.output.find("cannot resume"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("flights_per_variant"), std::string::npos) << result.output;
}

TEST(CampaignEngineTest, ReplayReproducesARecordedFlightExactlyWithAFullRateTrace) {
  const TempPath out("replay"), trace("replay_trace.csv");
  ASSERT_EQ(RunSmall(out.str(), "--flights 4"), "");
  const auto result = Ridgeline("replay " + out.str() + " --flight 3 --variant pid --trace " + trace.str());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("identical to the record"), std::string::npos);
  std::ifstream file(trace.path());
  int rows = 0;
  for (std::string line; std::getline(file, line);) ++rows;
  EXPECT_EQ(rows, 1 + 4001);  // header + 4 s at 1 kHz, both ends
}

TEST(CampaignEngineTest, ReplayAndReportWriteTheFlightAsAPx4Ulog) {
  const TempPath out("replay_ulog"), trace("replay_ulog_trace.csv"), ulog("replay_ulog.ulg"),
      report("replay_ulog_report");
  ASSERT_EQ(RunSmall(out.str(), "--flights 2"), "");
  const auto replayed =
      Ridgeline("replay " + out.str() + " --flight 1 --variant pid --trace " + trace.str() + " --ulog " + ulog.str());
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  EXPECT_NE(replayed.output.find("identical to the record"), std::string::npos);
  const std::string magic("ULog\x01\x12\x35\x01", 8);
  EXPECT_EQ(test::ReadFile(ulog.path()).rfind(magic, 0), 0u);
  EXPECT_NE(test::ReadFile(ulog.path()).find("vehicle_local_position:uint64_t timestamp;"), std::string::npos);
  const auto reported = Ridgeline("report " + out.str() + " --worst 1 --ulog --out " + report.str());
  ASSERT_EQ(reported.exit_code, 0) << reported.output;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(report.path() / "ulog")) {
    EXPECT_EQ(test::ReadFile(entry.path()).rfind(magic, 0), 0u) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 2);  // the worst flight of each of the two variants
}

TEST(CampaignEngineTest, DryRunWritesEveryFlightsDrawnParametersAndFliesNothing) {
  const TempPath out("dry"), flown("dry_flown");
  ASSERT_EQ(RunSmall(out.str(), "--dry-run"), "");
  EXPECT_FALSE(std::filesystem::exists(out.path() / "flights"));
  std::ifstream csv(out.path() / "parameters.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("flight,mission.heading_deg,mission.set_clearance_m,mission.speed_m_s,", 0), 0u) << header;
  std::vector<std::string> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 7u);
  // The drawn values are those the flights then fly.
  ASSERT_EQ(RunSmall(flown.str(), "--flights 7 --variants pid"), "");
  const nlohmann::json record = nlohmann::json::parse(test::ReadFile(flown.path() / "flights/pid/000005.json"));
  const std::string speed = record["parameters"]["mission.speed_m_s"].dump();
  EXPECT_NE(rows[5].find("," + speed + ","), std::string::npos) << rows[5] << " vs " << speed;
  EXPECT_EQ(rows[5].rfind("5,", 0), 0u);
}

TEST(CampaignEngineTest, GivenMalformedSpecsThenRunRefusesNamingFileAndPathAndWritesNothing) {
  const TempPath specs("malformed_specs"), out("malformed_out");
  std::filesystem::create_directories(specs.path());
  const nlohmann::json good = nlohmann::json::parse(test::ReadFile(SmallCampaign()));
  struct Case {
    std::string name;
    std::function<void(nlohmann::json&)> change;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"unknown_path",
       [](nlohmann::json& s) {
         s["dispersions"]["mission.sped_m_s"] = {{"kind", "uniform"}, {"low", 1}, {"high", 2}};
       },
       ": /dispersions/mission.sped_m_s: unknown scenario path (no field /scenario/mission/sped_m_s"},
      {"wrong_type",
       [](nlohmann::json& s) {
         s["dispersions"]["gnc.height.controller"] = {{"kind", "uniform"}, {"low", 1}, {"high", 2}};
       },
       ": /dispersions/gnc.height.controller: kind uniform needs a numeric scenario field, found string \"cascade\""},
      {"wrong_bound_type", [](nlohmann::json& s) { s["dispersions"]["mission.speed_m_s"]["low"] = "slow"; },
       ": /dispersions/mission.speed_m_s/low: expected a number, found string \"slow\""},
      {"negative_count", [](nlohmann::json& s) { s["flights"] = -3; },
       ": /flights: expected an integer in [1, 10000000], found number -3"},
      {"bad_kind", [](nlohmann::json& s) { s["dispersions"]["mission.speed_m_s"]["kind"] = "gaussian"; },
       ": /dispersions/mission.speed_m_s/kind: expected one of choice, csv, integer_uniform, log_uniform, normal, "
       "truncated_normal, uniform, found string \"gaussian\""},
      {"bad_obstacle_kind",
       [](nlohmann::json& s) {
         s["scenario"]["world"]["random_obstacles"] = {{{"kind", "tree"}, {"per_100m", 1}}};
       },
       ": /scenario/world/random_obstacles/0/kind: expected one of \"box\", \"cylinder\", \"wall\", found string "
       "\"tree\""},
      {"variant_overrides_dispersed", [](nlohmann::json& s) { s["variants"]["pid"]["mission.speed_m_s"] = 1.0; },
       ": /variants/pid/mission.speed_m_s: this path is also dispersed"},
      // Found by the spec fuzzer: an empty token at an array made nlohmann's
      // contains() throw out_of_range.404, which escaped the reader.
      {"empty_array_index_dispersed",
       [](nlohmann::json& s) {
         s["dispersions"]["world.boxes..size_m"] = {{"kind", "uniform"}, {"low", 1}, {"high", 2}};
       },
       ": /dispersions/world.boxes..size_m: unknown scenario path (no field /scenario/world/boxes//size_m"},
      {"empty_array_index_overridden", [](nlohmann::json& s) { s["variants"]["pid"]["world.boxes..size_m"] = 1.0; },
       ": /variants/pid/world.boxes..size_m: unknown scenario path (no field /scenario/world/boxes//size_m"},
  };
  for (const Case& c : cases) {
    nlohmann::json spec = good;
    c.change(spec);
    const std::string path = (specs.path() / (c.name + ".json")).string();
    std::ofstream(path) << spec.dump(2);
    std::filesystem::copy_file(test::SourcePath("tests/campaigns/data/headings.csv"), specs.path() / "headings.csv",
                               std::filesystem::copy_options::overwrite_existing);
    for (const std::string command : {"run", "validate"}) {
      const auto result = Ridgeline(command + " " + path + (command == "run" ? " --out " + out.str() : ""));
      EXPECT_EQ(result.exit_code, 65) << c.name << ": " << result.output;
      EXPECT_NE(result.output.find(path + c.expected), std::string::npos) << c.name << ": " << result.output;
      EXPECT_FALSE(std::filesystem::exists(out.path())) << c.name;
    }
  }
  const auto bad_json =
      Ridgeline("run " + test::SourcePath("tests/campaigns/data/bad_json.json") + " --out " + out.str());
  EXPECT_EQ(bad_json.exit_code, 65);
  EXPECT_NE(bad_json.output.find("bad_json.json: invalid JSON"), std::string::npos) << bad_json.output;
  EXPECT_FALSE(std::filesystem::exists(out.path()));
}

}  // namespace
}  // namespace ridgeline
