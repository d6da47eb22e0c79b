// The determinism suite (ctest -L determinism, docs/reliability.md): with the
// thread-count, shard-split and resume tests of campaign_engine_test.cc and
// ridgeline_cli_test.cc and the kill/resume script, labelled by
// determinism_labels.cmake. This file adds what they do not cover: repeated
// runs and a 2-way shard split, compared through one printed results hash
// (over every file of the campaign directory: records, manifest, summary).

#include <gtest/gtest.h>

#include <iostream>

#include "campaign_test_support.h"
#include "results/record_checksum.h"

namespace ridgeline {
namespace {

using test::Ridgeline;
using test::SmallCampaign;
using test::TempPath;

/// ContentHash over "<relative path>\n<content>\n" of every file, in path order.
std::string ResultsHash(const std::filesystem::path& directory) {
  std::string all;
  for (const auto& [path, content] : test::TreeContents(directory)) all += path + "\n" + content + "\n";
  return results::ContentHash(all);
}

std::string RunRidgeline(const std::string& arguments) {
  const auto result = Ridgeline(arguments);
  return result.exit_code == 0 ? "" : "exit " + std::to_string(result.exit_code) + ": " + result.output;
}

TEST(DeterminismTest, RepeatedRunsAndATwoShardSplitGiveOneResultsHash) {
  const TempPath first("determinism_first"), second("determinism_second"), shard0("determinism_shard0"),
      shard1("determinism_shard1"), merged("determinism_merged");
  const std::string run = "run " + SmallCampaign() + " --no-progress --threads 2 --out ";
  ASSERT_EQ(RunRidgeline(run + first.str()), "");
  ASSERT_EQ(RunRidgeline(run + second.str()), "");
  ASSERT_EQ(RunRidgeline(run + shard0.str() + " --shard 0/2"), "");
  ASSERT_EQ(RunRidgeline(run + shard1.str() + " --shard 1/2"), "");
  ASSERT_EQ(RunRidgeline("merge " + shard0.str() + " " + shard1.str() + " --out " + merged.str()), "");
  const std::string hash = ResultsHash(first.path());
  std::cout << "results hash of the small campaign: " << hash << "\n";
  EXPECT_EQ(test::TreeContents(first.path()).size(), 2u + 14u);  // manifest, summary, 2 x 7 records
  EXPECT_EQ(ResultsHash(second.path()), hash);
  EXPECT_EQ(ResultsHash(merged.path()), hash);
}

}  // namespace
}  // namespace ridgeline
