#include "results/subset_simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "rare_event_testing.h"
#include "test_support/rare_event_cases.h"

namespace ridgeline::results {
namespace {

using test_support::HalfSpacesCase;
using test_support::LinearCase;
using test_support::RareEventCase;
using test_support::SphereCase;
using test_support::TwoSidedCase;

SubsetSimulationOptions Options(int d, std::uint64_t seed) {
  SubsetSimulationOptions options;
  options.dimension = d;
  options.seed = seed;
  options.samples_per_level = 2000;
  options.budget = 200'000;
  return options;
}

/// The exact P_F lies in a 99.9 % interval (a 95 % one misses 1 case in 20 by design).
void ExpectWithinInterval(const RareEventCase& limit_state, SubsetSimulationOptions options) {
  options.confidence = 0.999;
  SubsetSimulation estimator(options);
  const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
  SCOPED_TRACE(limit_state.name + " P_F " + std::to_string(limit_state.exact));
  EXPECT_EQ(estimate.outcome, RareEventOutcome::kConverged);
  EXPECT_LE(estimate.lower, limit_state.exact);
  EXPECT_GE(estimate.upper, limit_state.exact);
  EXPECT_LE(estimate.evaluations, options.budget);
  EXPECT_GT(estimate.variance_reduction, 1.0);
}

TEST(SubsetSimulation, LinearLimitStatesFromOneInAThousandToOneInTenMillion) {
  for (const int d : {2, 5, 10, 20}) {
    for (const double p : {1e-3, 1e-5, 1e-7}) ExpectWithinInterval(LinearCase(d, p), Options(d, 11));
  }
}

TEST(SubsetSimulation, OutsideASphere) {
  ExpectWithinInterval(SphereCase(2, 1e-5), Options(2, 12));
  ExpectWithinInterval(SphereCase(10, 1e-5), Options(10, 13));
}

TEST(SubsetSimulation, SeveralRegions) {
  ExpectWithinInterval(TwoSidedCase(2, 1e-5), Options(2, 14));
  ExpectWithinInterval(HalfSpacesCase(5, 3, 1e-5), Options(5, 15));
}

// With the uncorrelated-levels CoV (sum of delta_j^2) this coverage was 0.86.
TEST(SubsetSimulation, IntervalCoversTheExactProbability) {
  const RareEventCase limit_state = LinearCase(2, 1e-4);
  const double coverage = Coverage(limit_state, 200, [](std::uint64_t seed) {
    SubsetSimulationOptions options = Options(2, seed);
    options.samples_per_level = 1000;
    return SubsetSimulation(options);
  });
  EXPECT_GE(coverage, 0.90);
}

TEST(SubsetSimulation, RepeatsRunsUntilTheTargetCov) {
  SubsetSimulationOptions options = Options(5, 51);
  options.samples_per_level = 1000;
  options.target_cov = 0.15;
  SubsetSimulation estimator(options);
  const RareEventCase limit_state = LinearCase(5, 1e-5);
  const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
  EXPECT_EQ(estimate.outcome, RareEventOutcome::kConverged);
  EXPECT_LE(estimate.cov, 0.15) << estimate.evaluations << " evaluations, " << estimate.stages << " levels";
  EXPECT_GT(estimate.evaluations, 1000 + 4 * 900);  // more than one run
  EXPECT_LE(estimate.lower, limit_state.exact);
  EXPECT_GE(estimate.upper, limit_state.exact);
}

TEST(SubsetSimulation, ResultDoesNotDependOnTheOrderOfTells) {
  const RareEventCase limit_state = LinearCase(5, 1e-5);
  SubsetSimulation in_order(Options(5, 31));
  const RareEventEstimate expected = RunRareEventEstimator(in_order, limit_state.margin);
  for (const std::uint64_t shuffle : {0U, 7U, 8U}) {
    SubsetSimulation shuffled(Options(5, 31));
    RunShuffled(shuffled, limit_state, shuffle);
    ExpectSameEstimate(shuffled.Result(), expected);
  }
}

TEST(SubsetSimulation, ReplayingTellsResumesTheRun) {
  const RareEventCase limit_state = LinearCase(5, 1e-5);
  SubsetSimulation first(Options(5, 32));
  const auto log = RunShuffled(first, limit_state, 9);
  for (const std::size_t flown : {std::size_t{1}, std::size_t{2100}, log.size() / 2, log.size() - 1}) {
    SubsetSimulation resumed(Options(5, 32));
    for (std::size_t i = 0; i < flown; ++i) resumed.Tell(log[i].first, log[i].second);
    ExpectSameEstimate(RunRareEventEstimator(resumed, limit_state.margin), first.Result());
  }
}

// Stopped above the failure domain, the run still bounds P_F from above:
// P_F <= P(g <= b_m).
TEST(SubsetSimulation, BudgetStopGivesAnUpperBoundOnly) {
  SubsetSimulationOptions options = Options(2, 61);
  options.samples_per_level = 1000;
  options.budget = 2500;
  SubsetSimulation estimator(options);
  const RareEventCase limit_state = LinearCase(2, 1e-6);
  const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
  EXPECT_EQ(estimate.outcome, RareEventOutcome::kBudgetExhausted);
  EXPECT_LE(estimate.evaluations, 2500);
  EXPECT_GT(estimate.unfinished_level, 0.0);
  EXPECT_EQ(estimate.lower, 0.0);
  EXPECT_GT(estimate.upper, limit_state.exact);
  EXPECT_LT(estimate.upper, 0.1);
}

TEST(SubsetSimulation, RefusesBadOptionsAndTells) {
  SubsetSimulationOptions options = Options(kMaxRareEventDimension + 1, 1);
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(SubsetSimulation{options}, std::invalid_argument);
  options = Options(2, 1);
  options.level_probability = 0.3;  // 1 / p0 not whole
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(SubsetSimulation{options}, std::invalid_argument);
  options = Options(2, 1);
  options.samples_per_level = 1005;  // N p0 not whole
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(SubsetSimulation{options}, std::invalid_argument);
  SubsetSimulation estimator(Options(2, 1));
  const long first = estimator.Ask().front().index;
  EXPECT_THROW(estimator.Tell(first, std::nan("")), std::invalid_argument);
  estimator.Tell(first, 1.0);
  EXPECT_THROW(estimator.Tell(first, 1.0), std::invalid_argument);
  EXPECT_THROW(estimator.Tell(first + 5000, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ridgeline::results
