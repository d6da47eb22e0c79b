// What people read: `fly` and `run` text output rounds numbers to the
// millisecond and millimetre, and the run summary counts every event once.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>

#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

const std::string kCarton = test::SourcePath("campaigns/specs/carton_box.json");

/// The first number in `text` with more than three digits after the point, or "".
std::string OverPrecise(const std::string& text) {
  std::smatch match;
  return std::regex_search(text, match, std::regex(R"(\d+\.\d{4,})")) ? match.str() : "";
}

TEST(HumanOutputTest, GivenFlyTextThenNumbersHaveAtMostThreeDecimals) {
  const test::CommandResult result = test::Ridgeline("fly " + kCarton + " --variant cascade --flight 0");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("step_up at t="), std::string::npos) << result.output;
  EXPECT_EQ(OverPrecise(result.output), "") << result.output;
}

TEST(HumanOutputTest, GivenRunTextThenEventsAreCountedOnceWithTheUnsettledOfThatTotal) {
  // Given 2 pid flights over the carton box (2 events each, the pid's step-ups never
  // settle), when run prints its per-variant line, then it counts all 4 events, and
  // the unsettled ones are part of those 4, with numbers rounded.
  const test::TempPath dir("human_output_run");
  const test::CommandResult result =
      test::Ridgeline("run " + kCarton + " --out " + dir.str() + " --flights 2 --variants pid --no-progress");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(result.output, match, std::regex(R"(pid: .*, (\d+) events, (\d+) unsettled\))")))
      << result.output;
  EXPECT_EQ(match[1].str(), "4") << result.output;
  EXPECT_GE(std::stoi(match[2].str()), 2) << result.output;
  EXPECT_LE(std::stoi(match[2].str()), 4) << result.output;
  EXPECT_EQ(OverPrecise(result.output), "") << result.output;
}

}  // namespace
}  // namespace ridgeline
