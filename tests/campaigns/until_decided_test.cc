// `ridgeline run --until-decided` end to end on the small campaign: the
// records equal a fixed run of the same size byte for byte, a killed run
// resumes to the same decision and files, the cap gives INCONCLUSIVE with the
// flights still needed, and bad flag combinations are refused.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "campaigns/record_store.h"
#include "results/flight_record.h"
#include "results/record_checksum.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

using test::Spawn;

namespace fs = std::filesystem;
using test::Ridgeline;
using test::SmallCampaign;
using test::TempPath;
using test::TreeDifference;

/// A gates file holding `gates` (JSON text of the array).
class GatesFile {
 public:
  GatesFile(const std::string& name, const std::string& gates) : path_(name + ".json") {
    std::ofstream(path_.path()) << gates;
  }
  std::string str() const { return path_.str(); }

 private:
  TempPath path_;
};

// No crash in the small campaign: each flight adds ln(0.75 / 0.5) to the
// SPRT's log-likelihood ratio, which reaches ln(1 / 0.05) at flight 8
// (ceil(2.996 / 0.405) = 8): with batches of 3 the look at 9 decides.
constexpr const char* kDecidingGate =
    R"([{"name": "crash", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.5,
         "indifference": 0.25, "confidence": 0.95}])";
// 0.05 against 0.025: ceil(ln 20 / ln(0.975 / 0.95)) = 116 flights without a crash decide.
constexpr const char* kSlowGate =
    R"([{"name": "crash", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05,
         "indifference": 0.025, "confidence": 0.95}])";

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(test::ReadFile(path)); }

TEST(UntilDecidedTest, DecidesAtTheFirstDecidingBatchAndItsRecordsEqualAFixedRunOfThatSize) {
  const GatesFile gates("until_gates", kDecidingGate);
  const TempPath until("until"), fixed("until_fixed");
  const auto run = Ridgeline("run " + SmallCampaign() + " --out " + until.str() + " --until-decided --batch 3" +
                             " --max-flights 30 --gates " + gates.str() + " --no-progress --threads 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("stopped: decided at 9 flights per variant"), std::string::npos) << run.output;
  const nlohmann::json summary = ReadJson(until.path() / "summary.json");
  EXPECT_EQ(summary["until_decided"]["stop_reason"], "decided");
  EXPECT_EQ(summary["until_decided"]["flights_per_variant"], 9);
  EXPECT_EQ(summary["until_decided"]["looks"], 3);
  ASSERT_EQ(summary["until_decided"]["gates"].size(), 2u);  // one per variant
  for (const nlohmann::json& gate : summary["until_decided"]["gates"]) {
    EXPECT_EQ(gate["verdict"], "PASS");
    EXPECT_EQ(gate["test"], "sprt");
    EXPECT_EQ(gate["decided_at_flights"], 9);
  }
  ASSERT_EQ(Ridgeline("run " + SmallCampaign() + " --out " + fixed.str() + " --flights 9 --no-progress --threads 1")
                .exit_code,
            0);
  EXPECT_EQ(TreeDifference(until.path() / "flights", fixed.path() / "flights"), "");
  // The manifests differ only in the plan (and so their checksum).
  nlohmann::json until_manifest = ReadJson(until.path() / "manifest.json");
  nlohmann::json fixed_manifest = ReadJson(fixed.path() / "manifest.json");
  EXPECT_EQ(until_manifest["until_decided"]["batch"], 3);
  EXPECT_EQ(until_manifest["until_decided"]["max_flights"], 30);
  EXPECT_EQ(until_manifest["until_decided"]["gates"], nlohmann::json::parse(kDecidingGate));
  until_manifest.erase("until_decided");
  until_manifest.erase(results::kManifestChecksumKey);
  fixed_manifest.erase(results::kManifestChecksumKey);
  EXPECT_EQ(until_manifest, fixed_manifest);
  // summary.json is the fixed run's plus the decision.
  nlohmann::json until_summary = summary;
  until_summary.erase("until_decided");
  EXPECT_EQ(until_summary, ReadJson(fixed.path() / "summary.json"));
  // The gate command agrees: sequentially on the plan's gates, and with fixed bounds on the same 9 flights.
  const auto sequential = Ridgeline("gate " + until.str());
  EXPECT_EQ(sequential.exit_code, 0) << sequential.output;
  EXPECT_NE(sequential.output.find("sequential: cascade / crash: sprt, decided at 9 flights"), std::string::npos)
      << sequential.output;
  EXPECT_EQ(Ridgeline("gate " + until.str() + " --gates " + gates.str()).exit_code, 0);
}

TEST(UntilDecidedTest, AtTheCapItIsInconclusiveWithTheFlightsStillNeeded) {
  const GatesFile gates("until_slow_gates", kSlowGate);
  const TempPath until("until_cap");
  const auto run = Ridgeline("run " + SmallCampaign() + " --out " + until.str() + " --until-decided --batch 3" +
                             " --max-flights 7 --gates " + gates.str() + " --no-progress");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("stopped: cap at 7 flights per variant"), std::string::npos) << run.output;
  // A fresh directory: 14 flights flown, none kept from before (its own earlier batches are not "before").
  EXPECT_NE(run.output.find("14 flights flown ("), std::string::npos) << run.output;
  const nlohmann::json summary = ReadJson(until.path() / "summary.json");
  EXPECT_EQ(summary["until_decided"]["stop_reason"], "cap");
  EXPECT_EQ(summary["until_decided"]["looks"], 3);  // 3, 6 and the cap 7
  for (const nlohmann::json& gate : summary["until_decided"]["gates"]) {
    EXPECT_EQ(gate["verdict"], "INCONCLUSIVE");
    EXPECT_EQ(gate["flights_needed"], static_cast<long>(std::ceil(std::log(20.0) / std::log(0.975 / 0.95))));
  }
  // The report judges the directory as `gate` does, by the plan's sequential
  // tests (the fixed-size test of a crash-free campaign would need
  // ceil(ln 0.05 / ln 0.95) = 59 flights, the SPRT 116), and says what
  // stopped the campaign.
  const TempPath report("until_cap_report");
  const auto written = Ridgeline("report " + until.str() + " --out " + report.str() + " --worst 0");
  ASSERT_EQ(written.exit_code, 0) << written.output;
  const nlohmann::json report_summary = ReadJson(report.path() / "summary.json");
  ASSERT_FALSE(report_summary["gates"].empty());
  for (const nlohmann::json& gate : report_summary["gates"]) {
    EXPECT_EQ(gate["verdict"], "INCONCLUSIVE") << gate;
    EXPECT_EQ(gate["flights_needed"], 116) << gate;
  }
  std::ifstream page(report.path() / "report.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("until decided: cap at 7 flights per variant (batches of 3, cap 7)"), std::string::npos);
}

int CountRecords(const fs::path& root) {
  int count = 0;
  std::error_code error;
  if (!fs::exists(root / "flights", error)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(root / "flights", error)) {
    count += entry.is_regular_file() && results::ParseRecordFileName(entry.path().filename().string()).has_value();
  }
  return count;
}

TEST(UntilDecidedTest, AKilledRunResumesToTheSameDecisionAndFiles) {
  const GatesFile gates("until_resume_gates", kDecidingGate);
  const TempPath whole("until_whole"), killed("until_killed"), cut("until_cut");
  const std::string common = " --until-decided --batch 3 --max-flights 30 --gates " + gates.str() + " --no-progress";
  ASSERT_EQ(Ridgeline("run " + SmallCampaign() + " --out " + whole.str() + common).exit_code, 0);
  // SIGKILL in the second batch (records 6..11 of 18), then --resume.
  const pid_t child = Spawn({"run", SmallCampaign(), "--out", killed.str(), "--until-decided", "--batch", "3",
                             "--max-flights", "30", "--gates", gates.str(), "--no-progress", "--threads", "1"});
  for (int i = 0; i < 20000 && CountRecords(killed.path()) < 8; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  const auto resumed = Ridgeline("run " + SmallCampaign() + " --out " + killed.str() + common + " --resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(TreeDifference(whole.path(), killed.path()), "");
  // Killed in the third batch (manifest at 9, some of its records missing), or
  // between the second and the third (manifest at 6): the same again.
  for (const int manifest_flights : {9, 6}) {
    fs::remove_all(cut.path());
    fs::copy(whole.path(), cut.path(), fs::copy_options::recursive);
    fs::remove(cut.path() / "summary.json");
    for (const char* variant : {"pid", "cascade"}) {
      for (int flight = manifest_flights == 9 ? 7 : 6; flight < 9; ++flight) {
        fs::remove(results::RecordPath(cut.path(), variant, flight));
      }
    }
    if (manifest_flights == 6) {
      nlohmann::json manifest = ReadJson(cut.path() / "manifest.json");
      manifest.erase(results::kManifestChecksumKey);
      manifest["flights_per_variant"] = 6;
      manifest["counts"]["flights_per_variant"] = 6;
      manifest["counts"]["records"] = 12;
      std::ofstream(cut.path() / "manifest.json") << campaigns::SealManifest(manifest).dump(2) << "\n";
    }
    const auto finished = Ridgeline("run " + SmallCampaign() + " --out " + cut.str() + common + " --resume");
    EXPECT_EQ(finished.exit_code, 0) << finished.output;
    EXPECT_EQ(TreeDifference(whole.path(), cut.path()), "") << manifest_flights;
  }
}

TEST(UntilDecidedTest, ShardsFlownLookByLookAndMergedDecideAsTheUnshardedRun) {
  const GatesFile gates("until_shard_gates", kDecidingGate);
  const TempPath whole("until_shard_whole"), shard0("until_shard0"), shard1("until_shard1"), merged("until_merged");
  const std::string plan = " --until-decided --batch 3 --max-flights 30 --gates " + gates.str() + " --no-progress";
  ASSERT_EQ(Ridgeline("run " + SmallCampaign() + " --out " + whole.str() + plan).exit_code, 0);
  for (const int look : {3, 6, 9}) {
    for (int shard = 0; shard < 2; ++shard) {
      const auto run = Ridgeline("run " + SmallCampaign() + " --out " + (shard == 0 ? shard0 : shard1).str() + plan +
                                 " --shard " + std::to_string(shard) + "/2 --flights " + std::to_string(look));
      ASSERT_EQ(run.exit_code, 0) << run.output;
    }
    ASSERT_EQ(Ridgeline("merge " + shard0.str() + " " + shard1.str() + " --out " + merged.str() + " --force").exit_code,
              0);
    const auto gate = Ridgeline("gate " + merged.str());
    EXPECT_EQ(gate.exit_code, look < 9 ? 2 : 0) << look << "\n" << gate.output;
    EXPECT_NE(gate.output.find("sequential: pid / crash: sprt"), std::string::npos) << gate.output;
  }
  EXPECT_EQ(TreeDifference(whole.path() / "flights", merged.path() / "flights"), "");
  EXPECT_EQ(test::ReadFile(whole.path() / "manifest.json"), test::ReadFile(merged.path() / "manifest.json"));
  // A count that is no look of the plan is refused.
  const auto off = Ridgeline("run " + SmallCampaign() + " --out " + shard0.str() + plan + " --shard 0/2 --flights 10");
  EXPECT_EQ(off.exit_code, 65) << off.output;
  EXPECT_NE(off.output.find("is no look of the plan"), std::string::npos) << off.output;
}

TEST(UntilDecidedTest, ResumingWithAnotherPlanIsRefused) {
  const GatesFile gates("until_plan_gates", kDecidingGate);
  const TempPath until("until_plan");
  ASSERT_EQ(Ridgeline("run " + SmallCampaign() + " --out " + until.str() +
                      " --until-decided --batch 3 --max-flights 30" + " --gates " + gates.str() + " --no-progress")
                .exit_code,
            0);
  const auto other = Ridgeline("run " + SmallCampaign() + " --out " + until.str() +
                               " --until-decided --batch 4 --max-flights 30 --gates " + gates.str() + " --resume");
  EXPECT_EQ(other.exit_code, 73) << other.output;
  EXPECT_NE(other.output.find("until_decided"), std::string::npos) << other.output;
  // A fixed run does not extend an until-decided directory either.
  EXPECT_NE(Ridgeline("run " + SmallCampaign() + " --out " + until.str() + " --flights 12 --resume").exit_code, 0);
}

TEST(UntilDecidedTest, BadFlagCombinationsAreRefusedWithExit65AndNothingWritten) {
  const GatesFile gates("until_flag_gates", kDecidingGate);
  const TempPath out("until_flags");
  const std::string run = "run " + SmallCampaign() + " --out " + out.str() + " ";
  const std::string with_gates = " --gates " + gates.str();
  struct Case {
    std::string arguments;
    std::string message;
  };
  for (const Case& bad : std::vector<Case>{
           {"--until-decided --flights 5" + with_gates, "--until-decided excludes --flights"},
           {"--until-decided --batch 0" + with_gates, "--batch must be >= 1"},
           {"--until-decided --batch 5 --max-flights 4" + with_gates, "--max-flights 4 is below --batch 5"},
           {"--until-decided --max-flights 0" + with_gates, "--max-flights must be >= 1"},
           {"--until-decided --shard 0/2" + with_gates, "--until-decided with --shard flies one look of the plan"},
           {"--until-decided --dry-run" + with_gates, "--until-decided excludes --dry-run"},
           {"--batch 3", "need --until-decided"},
           {"--max-flights 3", "need --until-decided"},
           {"--until-decided", "--until-decided needs gates"},
       }) {
    const auto result = Ridgeline(run + bad.arguments);
    EXPECT_EQ(result.exit_code, 65) << bad.arguments << "\n" << result.output;
    EXPECT_NE(result.output.find(bad.message), std::string::npos) << bad.arguments << "\n" << result.output;
    EXPECT_FALSE(fs::exists(out.path())) << bad.arguments;
  }
  // A design laid out over the declared flight count cannot grow batch by batch.
  const auto fixed_design = Ridgeline("run " + test::SourcePath("campaigns/specs/designs/carton_box_sensitivity.json") +
                                      " --out " + out.str() + " --until-decided" + with_gates);
  EXPECT_EQ(fixed_design.exit_code, 65) << fixed_design.output;
  EXPECT_NE(fixed_design.output.find("/design: saltelli is defined over the 768 declared flights"), std::string::npos)
      << fixed_design.output;
  EXPECT_FALSE(fs::exists(out.path()));
  const GatesFile no_region("until_zero_gates",
                            R"([{"metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0}])");
  const auto zero = Ridgeline(run + "--until-decided --gates " + no_region.str());
  EXPECT_EQ(zero.exit_code, 65) << zero.output;
  EXPECT_NE(zero.output.find("cannot be decided sequentially"), std::string::npos) << zero.output;
  EXPECT_FALSE(fs::exists(out.path()));
}

}  // namespace
}  // namespace ridgeline
