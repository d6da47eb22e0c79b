#include "results/rare_event_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "rare_event_testing.h"

namespace ridgeline::results {
namespace {

constexpr double kZ95 = 1.6448536269514722;  // Phi^-1(0.95)

GateSpec RateGate(double threshold) {
  GateSpec gate;
  gate.name = "crash rate";
  gate.metric = "crash";
  gate.statistic = "rate";
  gate.comparison = "<=";
  gate.threshold = threshold;
  gate.confidence = 0.95;
  return gate;
}

double Upper(double p, double cov) { return p * std::exp(kZ95 * std::sqrt(std::log1p(cov * cov))); }
double Lower(double p, double cov) { return p * std::exp(-kZ95 * std::sqrt(std::log1p(cov * cov))); }

TEST(RareEventGate, PassWhenTheUpperBoundMeetsTheThreshold) {
  // Upper(5e-6, 0.1) = 5.86e-6 <= 1e-5.
  const GateResult result = DecideRareRateGate(ConvergedEstimate(5e-6, 0.1, 20'000), RateGate(1e-5));
  EXPECT_EQ(result.verdict, Verdict::kPass);
  EXPECT_NEAR(result.bound, Upper(5e-6, 0.1), 1e-18);
  EXPECT_EQ(result.flights, 20'000);
  EXPECT_EQ(result.flights_needed, 0);
}

TEST(RareEventGate, FailWhenTheLowerBoundExceedsTheThreshold) {
  // Lower(2e-5, 0.1) = 1.70e-5 > 1e-5.
  const GateResult result = DecideRareRateGate(ConvergedEstimate(2e-5, 0.1, 20'000), RateGate(1e-5));
  EXPECT_EQ(result.verdict, Verdict::kFail);
  EXPECT_GT(Lower(2e-5, 0.1), 1e-5);
}

TEST(RareEventGate, InconclusiveWithTheEvaluationsThatWouldDecideIt) {
  const double p = 8e-6;
  const double cov = 0.3;
  const long n = 10'000;
  const GateResult result = DecideRareRateGate(ConvergedEstimate(p, cov, n), RateGate(1e-5));
  EXPECT_EQ(result.verdict, Verdict::kInconclusive);
  ASSERT_GT(result.flights_needed, n);
  // At flights_needed, the same estimate with CoV ~ 1/sqrt(N) passes; one fewer does not.
  const auto cov_at = [&](long m) { return cov * std::sqrt(static_cast<double>(n) / static_cast<double>(m)); };
  EXPECT_LE(Upper(p, cov_at(result.flights_needed)), 1e-5);
  EXPECT_GT(Upper(p, cov_at(result.flights_needed - 1)), 1e-5);
  EXPECT_EQ(
      DecideRareRateGate(ConvergedEstimate(p, cov_at(result.flights_needed), result.flights_needed), RateGate(1e-5))
          .verdict,
      Verdict::kPass);
}

TEST(RareEventGate, NoFailureSeenIsNeverAPass) {
  RareEventEstimate nothing;
  nothing.outcome = RareEventOutcome::kNoFailureSeen;
  nothing.cov = std::numeric_limits<double>::infinity();
  nothing.evaluations = 1'000'000;
  CompleteRareEventEstimate(&nothing);
  const GateResult result = DecideRareRateGate(nothing, RateGate(1e-5));
  EXPECT_EQ(result.verdict, Verdict::kInconclusive);
  EXPECT_EQ(result.flights_needed, 0);
}

TEST(RareEventGate, RefusesOtherGates) {
  GateSpec gate = RateGate(1e-5);
  gate.comparison = ">=";
  EXPECT_THROW(DecideRareRateGate(ConvergedEstimate(1e-6, 0.1, 10), gate), std::invalid_argument);
  gate = RateGate(1e-5);
  gate.statistic = "mean";
  EXPECT_THROW(DecideRareRateGate(ConvergedEstimate(1e-6, 0.1, 10), gate), std::invalid_argument);
}

RareEventEvidence Evidence(double p, double cov, long flights) {
  RareEventEvidence evidence;
  evidence.estimate = ConvergedEstimate(p, cov, flights);
  evidence.variant = "cascade";
  evidence.requirement = "crash";
  return evidence;
}

TEST(RareEventGates, RateGatesOfTheRequirementAreDecidedOnTheEstimateAndOthersAreNever) {
  GateSpec by_name = RateGate(1e-5);
  by_name.name = "crash";  // named like the requirement
  by_name.metric = "diverged";
  GateSpec other_mode = RateGate(1e-5);
  other_mode.name = "divergence rate";
  other_mode.metric = "diverged";
  GateSpec quantile = RateGate(1.0);
  quantile.name = "clearance p5";
  quantile.metric = "min_clearance_m";
  quantile.statistic = "p5";
  quantile.comparison = ">=";
  GateSpec other_variant = RateGate(1e-5);
  other_variant.variant = "pid";
  const std::vector<GateResult> results =
      DecideRareEventGates(Evidence(5e-6, 0.1, 20'000), {RateGate(1e-5), by_name, other_mode, quantile, other_variant});
  ASSERT_EQ(results.size(), 4U);  // not the gate of another variant
  EXPECT_EQ(results[0].verdict, Verdict::kPass);
  EXPECT_NEAR(results[0].bound, Upper(5e-6, 0.1), 1e-18);
  EXPECT_EQ(results[1].verdict, Verdict::kPass);
  EXPECT_EQ(results[2].verdict, Verdict::kInconclusive);
  EXPECT_TRUE(std::isnan(results[2].estimate));
  EXPECT_EQ(results[3].verdict, Verdict::kInconclusive);
  for (const GateResult& result : results) EXPECT_EQ(result.variant, "cascade");
  // A rate far above the threshold fails.
  EXPECT_EQ(DecideRareEventGates(Evidence(2e-5, 0.1, 20'000), {RateGate(1e-5)})[0].verdict, Verdict::kFail);
}

TEST(RareEventGates, FlightsThatAreNoEvidenceTurnAPassIntoInconclusiveButLeaveAFail) {
  RareEventEvidence evidence = Evidence(5e-6, 0.1, 20'000);
  evidence.not_evidence = 1;
  const GateResult pass = DecideRareEventGates(evidence, {RateGate(1e-5)})[0];
  EXPECT_EQ(pass.verdict, Verdict::kInconclusive);
  EXPECT_EQ(pass.not_flown, 1);
  EXPECT_NE(pass.detail.find("no evidence"), std::string::npos);
  evidence = Evidence(2e-5, 0.1, 20'000);
  evidence.not_evidence = 1;
  EXPECT_EQ(DecideRareEventGates(evidence, {RateGate(1e-5)})[0].verdict, Verdict::kFail);
}

TEST(RareEventGates, ASearchRunDecidesNoGate) {
  RareEventEvidence evidence = Evidence(5e-6, 0.1, 20'000);
  evidence.search = true;
  const GateResult result = DecideRareEventGates(evidence, {RateGate(1e-5)})[0];
  EXPECT_EQ(result.verdict, Verdict::kInconclusive);
  EXPECT_NE(result.detail.find("search"), std::string::npos);
}

}  // namespace
}  // namespace ridgeline::results
