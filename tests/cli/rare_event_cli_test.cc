// `ridgeline estimate`, `ridgeline search` and `gate` on their directories:
// the estimate's rate gates are decided on its bound (PASS, FAIL) and every
// other gate stays INCONCLUSIVE, in the table, JUnit and Markdown; a failing
// flight replays bit for bit; shard processes sharing a directory write what
// one process writes; bad requests exit 64 or 65 and write nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

const std::string& RareFlat() {
  static const std::string path = test::SourcePath("tests/campaigns/data/rare_flat.json");
  return path;
}

TEST(RareEventCliTest, GivenAnEstimateThenGateDecidesItsRateGatesAndLeavesTheOthersInconclusive) {
  const test::TempPath directory("rare_cli_estimate");
  const test::CommandResult estimate =
      test::Ridgeline("estimate " + RareFlat() + " --variant cascade --requirement floor_breach --out " +
                      directory.str() + " --budget 2000 --batch 100 --target-cov 0.3 --no-progress");
  ASSERT_EQ(estimate.exit_code, 0) << estimate.output;
  EXPECT_NE(estimate.output.find("P = "), std::string::npos) << estimate.output;
  EXPECT_NE(estimate.output.find("plain Monte Carlo for the same CoV"), std::string::npos) << estimate.output;
  const nlohmann::json result = nlohmann::json::parse(test::ReadFile(directory.path() / "estimate.json"));
  const double p = result["estimate"]["probability"].get<double>();
  ASSERT_GT(p, 1e-4);
  ASSERT_LT(p, 1e-3);

  // rate <= 0.01 passes, rate <= 1e-5 fails, the p5 quantile gate is not decided by this run.
  const test::CommandResult gate = test::Ridgeline("gate " + directory.str() + " --json");
  EXPECT_EQ(gate.exit_code, 1) << gate.output;
  const nlohmann::json verdicts = nlohmann::json::parse(gate.output);
  ASSERT_EQ(verdicts.size(), 3U) << gate.output;
  std::map<std::string, std::string> by_name;
  for (const nlohmann::json& verdict : verdicts) {
    by_name[verdict["name"].get<std::string>()] = verdict["verdict"].get<std::string>();
  }
  EXPECT_EQ(by_name["floor breach rate"], "PASS") << gate.output;
  EXPECT_EQ(by_name["tight floor breach rate"], "FAIL") << gate.output;
  EXPECT_EQ(by_name["clearance p5"], "INCONCLUSIVE") << gate.output;
  const std::string junit = test::ReadFile(directory.path() / "gates.junit.xml");
  EXPECT_NE(junit.find("tight floor breach rate"), std::string::npos);
  EXPECT_NE(junit.find("<failure"), std::string::npos);
  EXPECT_NE(test::ReadFile(directory.path() / "gates.md").find("floor breach rate"), std::string::npos);

  // Its most likely failure replays bit for bit.
  const long flight = result["most_likely_failure"]["flight"].get<long>();
  const test::CommandResult replay =
      test::Ridgeline("replay " + directory.str() + " --flight " + std::to_string(flight) + " --variant cascade");
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
}

TEST(RareEventCliTest, GivenASearchThenItPrintsTheFirstFailureAgainstAReferenceEstimateAndGateDecidesNothing) {
  const test::TempPath reference("rare_cli_reference");
  const test::TempPath directory("rare_cli_search");
  ASSERT_EQ(test::Ridgeline("estimate " + RareFlat() + " --variant cascade --requirement floor_breach --out " +
                            reference.str() + " --budget 800 --batch 100 --target-cov 0.3 --no-progress")
                .exit_code,
            0);
  const nlohmann::json estimate = nlohmann::json::parse(test::ReadFile(reference.path() / "estimate.json"));
  const double p = estimate["estimate"]["probability"].get<double>();
  ASSERT_GT(p, 0.0);
  const test::CommandResult search =
      test::Ridgeline("search " + RareFlat() + " --variant cascade --requirement floor_breach --out " +
                      directory.str() + " --budget 300 --no-progress --reference " + reference.str());
  ASSERT_EQ(search.exit_code, 0) << search.output;
  EXPECT_NE(search.output.find("first failure: flight "), std::string::npos) << search.output;
  EXPECT_NE(search.output.find("most likely failure"), std::string::npos) << search.output;
  const nlohmann::json result = nlohmann::json::parse(test::ReadFile(directory.path() / "estimate.json"));
  ASSERT_TRUE(result["first_failure"].is_number_integer());
  const double share = 100.0 * static_cast<double>(result["first_failure"].get<long>() + 1) * p;
  std::ostringstream expected;
  expected.precision(3);
  expected << "the search took " << share << " % of them";
  EXPECT_NE(search.output.find(expected.str()), std::string::npos) << search.output;
  EXPECT_LT(share, 25.0);
  const test::CommandResult gate = test::Ridgeline("gate " + directory.str());
  EXPECT_EQ(gate.exit_code, 2) << gate.output;
  // A reference that is no estimate of this requirement is refused.
  const test::CommandResult wrong =
      test::Ridgeline("search " + RareFlat() + " --variant cascade --requirement crash --out " + directory.str() +
                      "x --budget 100 --no-progress --reference " + reference.str());
  EXPECT_EQ(wrong.exit_code, 65) << wrong.output;
  EXPECT_NE(wrong.output.find("--reference"), std::string::npos) << wrong.output;
  const test::CommandResult missing =
      test::Ridgeline("search " + RareFlat() + " --variant cascade --requirement crash --out " + directory.str() +
                      "x --budget 100 --no-progress --reference " + directory.str() + "none");
  EXPECT_EQ(missing.exit_code, 65) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(directory.str() + "x"));
}

TEST(RareEventCliTest, GivenTwoShardProcessesSharingADirectoryThenTheirResultIsOneProcessesResult) {
  const test::TempPath whole("rare_cli_unsharded");
  const test::TempPath shared("rare_cli_shards");
  const std::string arguments =
      "estimate " + RareFlat() + " --variant cascade --requirement floor_breach --budget 200 --batch 100 --no-progress";
  ASSERT_EQ(test::Ridgeline(arguments + " --out " + whole.str()).exit_code, 0);
  // Shard 0 takes its index from a Slurm array's environment, shard 1 from --shard; both run at once.
  const std::string binary = test::RidgelineBinary();
  const test::CommandResult shards =
      test::Run("(SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_COUNT=2 " + binary + " " + arguments + " --out " +
                shared.str() + " > " + shared.str() + ".0.txt 2>&1; echo $? > " + shared.str() + ".0.rc) & " + binary +
                " " + arguments + " --out " + shared.str() + " --shard 1/2; code=$?; wait; cat " + shared.str() +
                ".0.txt; exit $((code + $(cat " + shared.str() + ".0.rc)))");
  std::filesystem::remove(shared.str() + ".0.txt");
  std::filesystem::remove(shared.str() + ".0.rc");
  ASSERT_EQ(shards.exit_code, 0) << shards.output;
  EXPECT_NE(shards.output.find("100 by the other shards; this is shard 0/2"), std::string::npos) << shards.output;
  EXPECT_NE(shards.output.find("100 by the other shards; this is shard 1/2"), std::string::npos) << shards.output;
  EXPECT_EQ(test::TreeDifference(whole.path(), shared.path()), "");
  EXPECT_EQ(test::Ridgeline(arguments + " --out " + shared.str() + " --shard-wait 5").exit_code, 64);
  EXPECT_EQ(test::Ridgeline(arguments + " --out " + shared.str() + " --shard 2/2").exit_code, 64);
  EXPECT_EQ(test::Ridgeline(arguments + " --out " + shared.str() + " --shard 0/2 --force").exit_code, 65);
}

TEST(RareEventCliTest, GivenBadRequestsThenTheyExitWithUsageOrInputErrorsAndWriteNothing) {
  const test::TempPath directory("rare_cli_refused");
  const std::string base = RareFlat() + " --variant cascade --out " + directory.str() + " --no-progress";
  const test::CommandResult unknown = test::Ridgeline("estimate " + base + " --requirement clearance");
  EXPECT_EQ(unknown.exit_code, 65) << unknown.output;
  EXPECT_NE(unknown.output.find("unknown requirement \"clearance\""), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("\"floor_breach\""), std::string::npos) << unknown.output;
  EXPECT_EQ(test::Ridgeline("estimate " + base + " --requirement crash --method mcmc").exit_code, 64);
  EXPECT_EQ(test::Ridgeline("estimate " + base).exit_code, 64);  // no --requirement
  EXPECT_EQ(test::Ridgeline("search " + base + " --requirement crash --method anneal").exit_code, 64);
  EXPECT_EQ(test::Ridgeline("estimate " + base + " --requirement crash --budget 50 --batch 100").exit_code, 65);
  EXPECT_FALSE(std::filesystem::exists(directory.path()));
  // A run's directory without its estimate (an unfinished run) is refused by gate.
  ASSERT_EQ(test::Ridgeline("estimate " + base + " --requirement crash --budget 100 --batch 100").exit_code, 0);
  std::filesystem::remove(directory.path() / "estimate.json");
  const test::CommandResult unfinished = test::Ridgeline("gate " + directory.str());
  EXPECT_EQ(unfinished.exit_code, 65) << unfinished.output;
  EXPECT_NE(unfinished.output.find("estimate.json"), std::string::npos) << unfinished.output;
}

}  // namespace
}  // namespace ridgeline
