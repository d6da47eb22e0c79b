#include "results/rare_event_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ridgeline::results {
namespace {

constexpr double kZ95 = 1.6448536269514722;  // Phi^-1(0.95)

RareEventEstimate Estimate(double p, double cov, long evaluations) {
  RareEventEstimate estimate;
  estimate.outcome = RareEventOutcome::kConverged;
  estimate.probability = p;
  estimate.cov = cov;
  estimate.evaluations = evaluations;
  CompleteRareEventEstimate(&estimate);
  return estimate;
}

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
  const GateResult result = DecideRareRateGate(Estimate(5e-6, 0.1, 20'000), RateGate(1e-5));
  EXPECT_EQ(result.verdict, Verdict::kPass);
  EXPECT_NEAR(result.bound, Upper(5e-6, 0.1), 1e-18);
  EXPECT_EQ(result.flights, 20'000);
  EXPECT_EQ(result.flights_needed, 0);
}

TEST(RareEventGate, FailWhenTheLowerBoundExceedsTheThreshold) {
  // Lower(2e-5, 0.1) = 1.70e-5 > 1e-5.
  const GateResult result = DecideRareRateGate(Estimate(2e-5, 0.1, 20'000), RateGate(1e-5));
  EXPECT_EQ(result.verdict, Verdict::kFail);
  EXPECT_GT(Lower(2e-5, 0.1), 1e-5);
}

TEST(RareEventGate, InconclusiveWithTheEvaluationsThatWouldDecideIt) {
  const double p = 8e-6;
  const double cov = 0.3;
  const long n = 10'000;
  const GateResult result = DecideRareRateGate(Estimate(p, cov, n), RateGate(1e-5));
  EXPECT_EQ(result.verdict, Verdict::kInconclusive);
  ASSERT_GT(result.flights_needed, n);
  // At flights_needed, the same estimate with CoV ~ 1/sqrt(N) passes; one fewer does not.
  const auto cov_at = [&](long m) { return cov * std::sqrt(static_cast<double>(n) / static_cast<double>(m)); };
  EXPECT_LE(Upper(p, cov_at(result.flights_needed)), 1e-5);
  EXPECT_GT(Upper(p, cov_at(result.flights_needed - 1)), 1e-5);
  EXPECT_EQ(
      DecideRareRateGate(Estimate(p, cov_at(result.flights_needed), result.flights_needed), RateGate(1e-5)).verdict,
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
  EXPECT_THROW(DecideRareRateGate(Estimate(1e-6, 0.1, 10), gate), std::invalid_argument);
  gate = RateGate(1e-5);
  gate.statistic = "mean";
  EXPECT_THROW(DecideRareRateGate(Estimate(1e-6, 0.1, 10), gate), std::invalid_argument);
}

}  // namespace
}  // namespace ridgeline::results
