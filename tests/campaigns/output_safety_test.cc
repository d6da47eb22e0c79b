// Output safety end to end through the `ridgeline` binary: no existing output
// is overwritten without --force, names from specs and manifests cannot leave
// the output directory, and a record or manifest that fails its checksum is
// refused (exit 65, naming the file) by gate, compare, report, replay, merge.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "campaigns/record_store.h"
#include "results/flight_table_loader.h"
#include "results/record_checksum.h"
#include "results/safe_name.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

using test::Ridgeline;
using test::SmallCampaign;
using test::TempPath;

/// A finished 3-flight run of the small campaign in a fresh directory.
class OutputSafetyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    campaign_ = new TempPath("safety_campaign");
    const auto result =
        Ridgeline("run " + SmallCampaign() + " --out " + campaign_->str() + " --flights 3 --no-progress");
    ASSERT_EQ(result.exit_code, 0) << result.output;
    gates_ = test::SourcePath("tests/campaigns/data/small_gates.json");
  }
  static void TearDownTestSuite() { delete campaign_; }

  /// A copy of the campaign to damage.
  static void CopyCampaign(const TempPath& to) {
    std::filesystem::copy(campaign_->path(), to.path(), std::filesystem::copy_options::recursive);
  }
  static void EditJson(const std::filesystem::path& path, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json document = nlohmann::json::parse(test::ReadFile(path));
    edit(document);
    std::ofstream(path, std::ios::trunc) << document.dump(2);
  }

  static TempPath* campaign_;
  static std::string gates_;
};
TempPath* OutputSafetyTest::campaign_ = nullptr;
std::string OutputSafetyTest::gates_;

TEST_F(OutputSafetyTest, GivenAnExistingTraceFileThenFlyRefusesWithoutForceAndKeepsIt) {
  const TempPath directory("safety_trace");
  std::filesystem::create_directories(directory.path());
  const auto trace = directory.path() / "trace.csv";
  std::ofstream(trace) << "precious";
  const auto refused = Ridgeline("fly " + SmallCampaign() + " --variant pid --trace " + trace.string());
  EXPECT_EQ(refused.exit_code, 73) << refused.output;
  EXPECT_NE(refused.output.find(trace.string() + ": exists (use --force to overwrite it)"), std::string::npos)
      << refused.output;
  EXPECT_EQ(test::ReadFile(trace), "precious");
  const auto forced = Ridgeline("fly " + SmallCampaign() + " --variant pid --trace " + trace.string() + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(test::ReadFile(trace).rfind("time_s,", 0), 0u);  // the CSV header replaced it
}

TEST_F(OutputSafetyTest, GivenAnExistingUlogFileThenFlyRefusesWithoutForceAndKeepsIt) {
  const TempPath directory("safety_ulog");
  std::filesystem::create_directories(directory.path());
  const auto ulog = directory.path() / "flight.ulg";
  const auto trace = directory.path() / "trace.csv";
  std::ofstream(ulog) << "precious";
  const auto refused =
      Ridgeline("fly " + SmallCampaign() + " --variant pid --trace " + trace.string() + " --ulog " + ulog.string());
  EXPECT_EQ(refused.exit_code, 73) << refused.output;
  EXPECT_NE(refused.output.find(ulog.string() + ": exists (use --force to overwrite it)"), std::string::npos)
      << refused.output;
  EXPECT_EQ(test::ReadFile(ulog), "precious");
  EXPECT_FALSE(std::filesystem::exists(trace));  // refused before anything was written
  const auto forced = Ridgeline("fly " + SmallCampaign() + " --variant pid --ulog " + ulog.string() + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(test::ReadFile(ulog).rfind(std::string("ULog\x01\x12\x35\x01", 8), 0), 0u);  // the ULog header
}

TEST_F(OutputSafetyTest, GivenOnePathForTraceAndUlogThenFlyRefusesAndWritesNothing) {
  const TempPath directory("safety_same");
  std::filesystem::create_directories(directory.path());
  const auto path = directory.path() / "flight.out";
  const auto refused =
      Ridgeline("fly " + SmallCampaign() + " --variant pid --trace " + path.string() + " --ulog " + path.string());
  EXPECT_EQ(refused.exit_code, 73) << refused.output;
  EXPECT_NE(refused.output.find("given for both --trace and --ulog"), std::string::npos) << refused.output;
  EXPECT_TRUE(std::filesystem::is_empty(directory.path()));
}

TEST_F(OutputSafetyTest, GivenExistingGateFilesThenGivenPathsNeedForceAndDefaultsAreRewritten) {
  const TempPath directory("safety_gate");
  CopyCampaign(directory);
  const auto junit = directory.path() / "mine.xml";
  std::ofstream(junit) << "precious";
  const auto refused = Ridgeline("gate " + directory.str() + " --gates " + gates_ + " --junit " + junit.string());
  EXPECT_EQ(refused.exit_code, 73) << refused.output;
  EXPECT_EQ(test::ReadFile(junit), "precious");
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "gates.md"));  // refused before anything was written
  // The default files in DIR are gate's own: a second call rewrites them
  // (a verdict, 0 pass / 1 fail / 2 inconclusive with 3 flights, not a refusal).
  EXPECT_LE(Ridgeline("gate " + directory.str() + " --gates " + gates_).exit_code, 2);
  EXPECT_TRUE(std::filesystem::exists(directory.path() / "gates.md"));
  EXPECT_LE(Ridgeline("gate " + directory.str() + " --gates " + gates_).exit_code, 2);
  EXPECT_LE(
      Ridgeline("gate " + directory.str() + " --gates " + gates_ + " --junit " + junit.string() + " --force").exit_code,
      2);
  EXPECT_NE(test::ReadFile(junit).find("<testsuites"), std::string::npos);
}

TEST_F(OutputSafetyTest, GivenANonEmptyDirectoryThenReportMergeAndWorldRefuseWithoutForce) {
  const TempPath directory("safety_nonempty");
  std::filesystem::create_directories(directory.path());
  std::ofstream(directory.path() / "keep.txt") << "precious";
  const auto report = Ridgeline("report " + campaign_->str() + " --worst 0 --out " + directory.str());
  EXPECT_EQ(report.exit_code, 73) << report.output;
  EXPECT_NE(report.output.find("output directory is not empty (use --force to overwrite it)"), std::string::npos)
      << report.output;
  const auto merge = Ridgeline("merge " + campaign_->str() + " --out " + directory.str());
  EXPECT_EQ(merge.exit_code, 73) << merge.output;
  const auto world = Ridgeline("world " + SmallCampaign() + " --out " + directory.str());
  EXPECT_EQ(world.exit_code, 73) << world.output;
  EXPECT_EQ(test::TreeContents(directory.path()).size(), 1u);  // only keep.txt
  EXPECT_EQ(test::ReadFile(directory.path() / "keep.txt"), "precious");
}

TEST_F(OutputSafetyTest, GivenRunForceThenTheDerivedFilesGoAndReportCanBeWrittenAgain) {
  const TempPath directory("safety_force");
  ASSERT_EQ(Ridgeline("run " + SmallCampaign() + " --out " + directory.str() + " --flights 2 --no-progress").exit_code,
            0);
  ASSERT_EQ(Ridgeline("report " + directory.str() + " --worst 0").exit_code, 0);
  EXPECT_EQ(Ridgeline("report " + directory.str() + " --worst 0").exit_code, 73);  // DIR/report holds the first one
  ASSERT_EQ(Ridgeline("run " + SmallCampaign() + " --out " + directory.str() + " --flights 2 --no-progress --force")
                .exit_code,
            0);
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "report"));
  EXPECT_EQ(Ridgeline("report " + directory.str() + " --worst 0").exit_code, 0);
}

TEST_F(OutputSafetyTest, GivenATamperedRecordThenGateCompareReportAndReplayRefuseNamingIt) {
  const TempPath directory("safety_tampered");
  CopyCampaign(directory);
  const auto record = directory.path() / "flights/pid/000001.json";
  EditJson(record, [](nlohmann::json& d) { d["result"]["min_clearance_m"] = 9.0; });
  for (const std::string& command : {"gate " + directory.str() + " --gates " + gates_, "compare " + directory.str(),
                                     "report " + directory.str() + " --worst 0 --out " + directory.str() + "/report",
                                     "replay " + directory.str() + " --variant pid --flight 1"}) {
    const auto result = Ridgeline(command);
    EXPECT_EQ(result.exit_code, 65) << command << "\n" << result.output;
    EXPECT_NE(result.output.find(record.string()), std::string::npos) << command << "\n" << result.output;
    EXPECT_NE(result.output.find("checksum mismatch"), std::string::npos) << command << "\n" << result.output;
  }
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "report"));
  EXPECT_FALSE(std::filesystem::exists(directory.path() / "gates.md"));
}

TEST_F(OutputSafetyTest, GivenATamperedManifestThenEveryReaderRefusesNamingIt) {
  const TempPath directory("safety_manifest"), merged("safety_manifest_merged");
  CopyCampaign(directory);
  const auto manifest = directory.path() / "manifest.json";
  EditJson(manifest, [](nlohmann::json& d) { d["flights_per_variant"] = 2; });
  for (const std::string& command : {"gate " + directory.str() + " --gates " + gates_, "compare " + directory.str(),
                                     "report " + directory.str() + " --worst 0 --out " + directory.str() + "/report",
                                     "replay " + directory.str() + " --variant pid --flight 1",
                                     "merge " + directory.str() + " --out " + merged.str()}) {
    const auto result = Ridgeline(command);
    EXPECT_EQ(result.exit_code, 65) << command << "\n" << result.output;
    EXPECT_NE(result.output.find(manifest.string()), std::string::npos) << command << "\n" << result.output;
    EXPECT_NE(result.output.find("checksum mismatch"), std::string::npos) << command << "\n" << result.output;
  }
  EXPECT_FALSE(std::filesystem::exists(merged.path()));
}

TEST_F(OutputSafetyTest, GivenASealedManifestNamingAnEscapingVariantThenReadersRefuseIt) {
  // A forger who reseals the manifest still cannot make a reader use "../x" as a folder.
  const TempPath directory("safety_escape"), merged("safety_escape_merged");
  CopyCampaign(directory);
  const auto manifest = directory.path() / "manifest.json";
  EditJson(manifest, [](nlohmann::json& d) {
    d["variants"] = {"../../escaped", "pid"};
    d = results::Seal(d, results::kManifestChecksumKey);
  });
  EXPECT_THROW(campaigns::RecordStore store(directory.path()), campaigns::RecordError);
  try {
    results::LoadFlightTable(directory.str());
    FAIL() << "expected InputError";
  } catch (const results::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("\"../../escaped\" contains a path separator"), std::string::npos)
        << error.what();
  }
  const auto merge = Ridgeline("merge " + directory.str() + " --out " + merged.str());
  EXPECT_EQ(merge.exit_code, 65) << merge.output;
  EXPECT_FALSE(std::filesystem::exists(merged.path()));
  EXPECT_FALSE(std::filesystem::exists(directory.path().parent_path().parent_path() / "escaped"));
}

TEST_F(OutputSafetyTest, GivenSpecNamesThatLeaveTheDirectoryThenValidateRefusesEachWithTheReason) {
  const TempPath directory("safety_names");
  std::filesystem::create_directories(directory.path());
  const nlohmann::json base = nlohmann::json::parse(test::ReadFile(SmallCampaign()));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"../x", "contains a path separator"},
      {"/etc", "is an absolute path"},
      {"a/b", "contains a path separator"},
      {"..", "a relative path component"},
      {std::string("a\0b", 3), "contains a NUL byte"},
      {"a b", "contains \" \""},
      {std::string(65, 'a'), "has 65 characters (at most 64)"}};
  for (const auto& [name, reason] : cases) {
    nlohmann::json spec = base;
    spec["dispersions"].erase("mission.heading_deg");
    spec["variants"][name] = nlohmann::json::object();
    const auto path = directory.path() / "spec.json";
    std::ofstream(path, std::ios::trunc) << spec.dump();
    const auto result = Ridgeline("validate " + path.string());
    EXPECT_EQ(result.exit_code, 65) << result.output;
    EXPECT_NE(result.output.find(reason), std::string::npos) << reason << "\n" << result.output;
  }
}

TEST(SafeNameTest, OrdinaryNamesPassAndEveryEscapeHasItsReason) {
  EXPECT_EQ(results::UnsafeNameProblem("cascade_nav-ekf.v2"), "");
  EXPECT_EQ(results::UnsafeNameProblem(""), "is empty");
  EXPECT_EQ(results::UnsafeNameProblem("."), "is \".\", a relative path component");
  EXPECT_EQ(results::UnsafeNameProblem("/abs"), "is an absolute path (a name is one path component)");
  EXPECT_EQ(results::UnsafeNameProblem("a\\b"), "contains a path separator (a name is one path component)");
  EXPECT_EQ(results::UnsafeNameProblem("tab\there"), "contains byte 0x09 (allowed: A-Z a-z 0-9 _ . -)");
}

TEST(ResumeTest, GivenAnEmptyDirectoryWhenResumedThenTheRunStartsFresh) {
  // A run killed before it wrote its manifest leaves an empty directory.
  const TempPath directory("resume_empty"), reference("resume_empty_reference");
  std::filesystem::create_directories(directory.path());
  const std::string run = "run " + SmallCampaign() + " --flights 2 --no-progress --out ";
  const auto resumed = Ridgeline(run + directory.str() + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  ASSERT_EQ(Ridgeline(run + reference.str()).exit_code, 0);
  EXPECT_EQ(test::TreeDifference(reference.path(), directory.path()), "");
}

}  // namespace
}  // namespace ridgeline
