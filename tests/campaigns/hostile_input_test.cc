// Hostile input files through the `ridgeline` executable: JSON nested far
// deeper than any real file (the stack overflow it used to cause while the
// offending value was printed into the message), and values far longer than
// a message should quote. Each is refused with exit 65, naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

namespace fs = std::filesystem;

constexpr int kDeep = 100'000;

std::string Deep(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']');
}

void Write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// A finished 2-flight campaign of the small spec, copied fresh for each test.
class HostileInputTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    source_ = new test::TempPath("hostile_source");
    const test::CommandResult run = test::Ridgeline("run " + test::SmallCampaign() + " --out " + source_->str() +
                                                    " --flights 2 --threads 1 --no-progress");
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  static void TearDownTestSuite() {
    delete source_;
    source_ = nullptr;
  }
  void SetUp() override {
    fs::create_directories(scratch_.path());
    fs::copy(source_->path(), campaign(), fs::copy_options::recursive);
  }
  fs::path campaign() const { return scratch_.path() / "campaign"; }
  fs::path file(const std::string& name) const { return scratch_.path() / name; }

  static test::TempPath* source_;
  test::TempPath scratch_{"hostile"};
};

test::TempPath* HostileInputTest::source_ = nullptr;

void ExpectRefused(const test::CommandResult& result, const fs::path& named) {
  EXPECT_EQ(result.exit_code, 65) << result.output.substr(0, 2000);
  EXPECT_NE(result.output.find(named.string()), std::string::npos) << result.output.substr(0, 2000);
  EXPECT_NE(result.output.find("limits::kMaxJsonDepth"), std::string::npos) << result.output.substr(0, 2000);
  EXPECT_LT(result.output.size(), 4000u);
}

TEST_F(HostileInputTest, GivenASpecNestedAHundredThousandLevelsThenEveryCommandReadingItRefusesItWithExit65) {
  const fs::path spec = file("deep.json");
  Write(spec, "{\"flights\": " + Deep(kDeep) + "}");
  ExpectRefused(test::Ridgeline("validate " + spec.string()), spec);
  ExpectRefused(test::Ridgeline("fly " + spec.string()), spec);
  ExpectRefused(test::Ridgeline("run " + spec.string() + " --out " + file("out").string() + " --no-progress"), spec);
  ExpectRefused(test::Ridgeline("world " + spec.string() + " --out " + file("world").string()), spec);
  EXPECT_FALSE(fs::exists(file("out")));
  EXPECT_FALSE(fs::exists(file("world")));
  // At the top level, and a tree deep enough to exhaust the stack while it was printed.
  Write(spec, Deep(kDeep));
  ExpectRefused(test::Ridgeline("validate " + spec.string()), spec);
}

TEST_F(HostileInputTest, GivenASpecValueOfAMegabyteThenTheMessageQuotesItShortened) {
  const fs::path spec = file("long.json");
  Write(spec, "{\"flights\": \"" + std::string(1'000'000, 'x') + "\"}");
  const test::CommandResult result = test::Ridgeline("validate " + spec.string());
  EXPECT_EQ(result.exit_code, 65) << result.output.substr(0, 2000);
  EXPECT_NE(result.output.find(spec.string() + ": /flights: expected an integer"), std::string::npos)
      << result.output.substr(0, 2000);
  EXPECT_LT(result.output.size(), 2000u);
}

TEST_F(HostileInputTest, GivenADeepGatesFileThenGateAndReportRefuseItWithExit65) {
  const fs::path gates = file("gates.json");
  Write(gates, Deep(kDeep));
  ExpectRefused(test::Ridgeline("gate " + campaign().string() + " --gates " + gates.string()), gates);
  ExpectRefused(test::Ridgeline("report " + campaign().string() + " --worst 0 --gates " + gates.string()), gates);
}

TEST_F(HostileInputTest, GivenADeepRecordThenReadersRefuseItAndResumeFliesItAgain) {
  const fs::path record = campaign() / "flights" / "pid" / "000001.json";
  const std::string original = test::ReadFile(record);
  Write(record, "{\"flight\": 1, \"result\": " + Deep(kDeep) + "}");
  const std::string gates = test::SourcePath("tests/campaigns/data/small_gates.json");
  ExpectRefused(test::Ridgeline("gate " + campaign().string() + " --gates " + gates), record);
  ExpectRefused(test::Ridgeline("replay " + campaign().string() + " --variant pid --flight 1"), record);
  ExpectRefused(test::Ridgeline("merge " + campaign().string() + " --out " + file("merged").string()), record);
  const test::CommandResult resume = test::Ridgeline("run " + test::SmallCampaign() + " --out " + campaign().string() +
                                                     " --flights 2 --resume --no-progress");
  ASSERT_EQ(resume.exit_code, 0) << resume.output;
  EXPECT_EQ(test::ReadFile(record), original);
}

TEST_F(HostileInputTest, GivenADeepManifestThenReportReplayMergeAndResumeRefuseIt) {
  const fs::path manifest = campaign() / "manifest.json";
  Write(manifest, "{\"spec\": " + Deep(kDeep) + "}");
  ExpectRefused(test::Ridgeline("report " + campaign().string() + " --out " + file("report").string()), manifest);
  ExpectRefused(test::Ridgeline("replay " + campaign().string() + " --variant pid --flight 0"), manifest);
  ExpectRefused(test::Ridgeline("merge " + campaign().string() + " --out " + file("merged").string()), manifest);
  ExpectRefused(test::Ridgeline("compare " + campaign().string()), manifest);
  EXPECT_FALSE(fs::exists(file("report")));
}

}  // namespace
}  // namespace ridgeline
