// The plain-text gate table (results::GatesTable) that `ridgeline gate` prints.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "results/gates.h"

namespace ridgeline::results {
namespace {

GateResult Result(const std::string& variant, const std::string& metric, double estimate, Verdict verdict) {
  GateResult result;
  result.variant = variant;
  result.verdict = verdict;
  result.gate.name = metric + " gate";
  result.gate.metric = metric;
  result.gate.statistic = "p95";
  result.gate.comparison = "<=";
  result.gate.threshold = 3.0;
  result.gate.confidence = 0.9;
  result.estimate = estimate;
  result.bound = estimate + 0.1;
  result.flights = 100;
  result.flights_needed = verdict == Verdict::kInconclusive ? 250 : 0;
  return result;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(GatesTableTest, GivenLongVariantAndRequirementThenEveryColumnStartsAtTheSameOffset) {
  // Given a 64-character variant name and a requirement longer than 40 characters beside
  // short ones, then each column begins at the same offset on every line (the estimate
  // column is right-aligned: it ends at the same offset).
  const std::string long_variant(64, 'v');
  const std::vector<GateResult> results = {
      Result("pid", "crash", 0.6219999999999999, Verdict::kPass),
      Result(long_variant, "adjustment_time_step_down_s_with_a_long_name", 1.25, Verdict::kInconclusive),
      Result("cascade", "min_clearance_m", 1.9, Verdict::kFail)};
  const std::vector<std::string> lines = Lines(GatesTable(results));
  ASSERT_EQ(lines.size(), 4u);
  const std::size_t variant_column = lines[0].find("variant");
  const std::size_t gate_column = lines[0].find("gate");
  const std::size_t estimate_end = lines[0].find("estimate") + std::string("estimate").size();
  EXPECT_EQ(lines[1].find("pid"), variant_column);
  EXPECT_EQ(lines[2].find(long_variant), variant_column);
  EXPECT_EQ(lines[1].find("p95(crash)"), gate_column);
  EXPECT_EQ(lines[2].find("p95(adjustment_time"), gate_column);
  EXPECT_EQ(lines[3].find("p95(min_clearance_m)"), gate_column);
  // Estimates rounded for reading: 0.622, not 0.6219999999999999.
  EXPECT_EQ(lines[1].find("0.622") + std::string("0.622").size(), estimate_end) << lines[1];
  EXPECT_EQ(lines[2].find("1.25") + std::string("1.25").size(), estimate_end) << lines[2];
  EXPECT_EQ(lines[1].find("0.6219999"), std::string::npos);
}

}  // namespace
}  // namespace ridgeline::results
