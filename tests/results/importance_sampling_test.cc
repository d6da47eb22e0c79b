#include "results/importance_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "rare_event_testing.h"
#include "test_support/rare_event_cases.h"

namespace ridgeline::results {
namespace {

using test_support::LinearCase;
using test_support::RareEventCase;
using test_support::SphereCase;
using test_support::TwoSidedCase;

CrossEntropyOptions Options(int d, std::uint64_t seed) {
  CrossEntropyOptions options;
  options.dimension = d;
  options.seed = seed;
  options.samples_per_stage = 1000;
  options.budget = 40'000;
  options.target_cov = 0.05;
  // A full covariance fitted from rho N = 100 points degenerates from d = 10 on.
  if (d >= 10) options.covariance = CrossEntropyCovariance::kIdentity;
  return options;
}

/// The exact P_F lies in a 99.9 % interval (a 95 % one misses 1 case in 20 by design).
void ExpectWithinInterval(const RareEventCase& limit_state, CrossEntropyOptions options) {
  options.confidence = 0.999;
  CrossEntropyImportanceSampling estimator(options);
  const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
  SCOPED_TRACE(limit_state.name + " P_F " + std::to_string(limit_state.exact));
  EXPECT_EQ(estimate.outcome, RareEventOutcome::kConverged);
  EXPECT_LE(estimate.lower, limit_state.exact);
  EXPECT_GE(estimate.upper, limit_state.exact);
  EXPECT_LE(estimate.cov, options.target_cov);
  EXPECT_LE(estimate.evaluations, options.budget);
  EXPECT_GT(estimate.variance_reduction, 1.0);
}

TEST(CrossEntropyImportanceSampling, LinearLimitStatesFromOneInAThousandToOneInTenMillion) {
  for (const int d : {2, 5, 10, 20}) {
    for (const double p : {1e-3, 1e-5, 1e-7}) ExpectWithinInterval(LinearCase(d, p), Options(d, 11));
  }
}

TEST(CrossEntropyImportanceSampling, OutsideASphere) {
  ExpectWithinInterval(SphereCase(2, 1e-5), Options(2, 12));
  ExpectWithinInterval(SphereCase(5, 1e-4), Options(5, 13));
}

TEST(CrossEntropyImportanceSampling, TwoOppositeRegions) {
  ExpectWithinInterval(TwoSidedCase(2, 1e-4), Options(2, 14));
}

TEST(CrossEntropyImportanceSampling, IntervalCoversTheExactProbability) {
  const RareEventCase limit_state = LinearCase(2, 1e-4);
  const double coverage = Coverage(limit_state, 300, [](std::uint64_t seed) {
    CrossEntropyOptions options = Options(2, seed);
    options.samples_per_stage = 300;
    options.target_cov = 0.2;
    return CrossEntropyImportanceSampling(options);
  });
  EXPECT_GE(coverage, 0.90);
}

TEST(CrossEntropyImportanceSampling, DefensiveMixtureBoundsEveryWeight) {
  for (const double alpha : {0.05, 0.3}) {
    CrossEntropyOptions options = Options(5, 21);
    options.defensive_weight = alpha;
    CrossEntropyImportanceSampling estimator(options);
    const RareEventCase limit_state = LinearCase(5, 1e-6);
    double largest_log_weight = -1e300;
    bool final_stage = false;
    while (!estimator.Finished()) {
      final_stage = final_stage || (!estimator.Levels().empty() && estimator.Levels().back() == 0.0);
      const std::vector<RareEventSample> batch(estimator.Ask().begin(), estimator.Ask().end());
      for (const RareEventSample& sample : batch) {
        if (final_stage) largest_log_weight = std::max(largest_log_weight, sample.log_likelihood_ratio);
        estimator.Tell(sample.index, limit_state.margin(sample.z));
      }
    }
    const RareEventEstimate estimate = estimator.Result();
    ASSERT_TRUE(final_stage);
    EXPECT_LE(largest_log_weight, std::log(1.0 / alpha) + 1e-12);
    EXPECT_GT(estimate.max_weight, 0.0);
    EXPECT_LE(estimate.max_weight, 1.0 / alpha * (1.0 + 1e-12));
    EXPECT_GT(estimate.effective_sample_size, 1.0);
  }
}

TEST(CrossEntropyImportanceSampling, ResultDoesNotDependOnTheOrderOfTells) {
  const RareEventCase limit_state = LinearCase(5, 1e-5);
  CrossEntropyImportanceSampling in_order(Options(5, 31));
  const RareEventEstimate expected = RunRareEventEstimator(in_order, limit_state.margin);
  for (const std::uint64_t shuffle : {0U, 7U, 8U}) {
    CrossEntropyImportanceSampling shuffled(Options(5, 31));
    RunShuffled(shuffled, limit_state, shuffle);
    ExpectSameEstimate(shuffled.Result(), expected);
  }
}

TEST(CrossEntropyImportanceSampling, ReplayingTellsResumesTheRun) {
  const RareEventCase limit_state = LinearCase(5, 1e-5);
  CrossEntropyImportanceSampling first(Options(5, 32));
  const auto log = RunShuffled(first, limit_state, 9);
  for (const std::size_t flown : {std::size_t{1}, std::size_t{1500}, log.size() / 2, log.size() - 1}) {
    CrossEntropyImportanceSampling resumed(Options(5, 32));
    for (std::size_t i = 0; i < flown; ++i) resumed.Tell(log[i].first, log[i].second);
    ExpectSameEstimate(RunRareEventEstimator(resumed, limit_state.margin), first.Result());
  }
}

TEST(CrossEntropyImportanceSampling, StopsAtTheBudget) {
  CrossEntropyOptions options = Options(10, 41);
  options.budget = 3500;
  options.target_cov = 0.0;
  CrossEntropyImportanceSampling estimator(options);
  const RareEventEstimate estimate = RunRareEventEstimator(estimator, LinearCase(10, 1e-6).margin);
  EXPECT_EQ(estimate.evaluations, 3500);
  EXPECT_NE(estimate.outcome, RareEventOutcome::kConverged);
}

TEST(CrossEntropyImportanceSampling, NoFailureIsNoEstimate) {
  CrossEntropyOptions options = Options(2, 42);
  options.budget = 2000;
  CrossEntropyImportanceSampling estimator(options);
  const RareEventEstimate estimate = RunRareEventEstimator(estimator, [](std::span<const double>) { return 1.0; });
  EXPECT_EQ(estimate.outcome, RareEventOutcome::kNoFailureSeen);
  EXPECT_EQ(estimate.probability, 0.0);
  EXPECT_EQ(estimate.lower, 0.0);
  EXPECT_EQ(estimate.upper, 1.0);
  EXPECT_EQ(estimate.evaluations, 2000);
}

TEST(CrossEntropyImportanceSampling, WithoutALevelFloorTheStagesKeepLoweringTheMargin) {
  // g = 3 - z_1: the failure domain starts at z_1 = 3; the least margin is
  // unbounded, so the cross-entropy method walks on past the boundary.
  const auto margin = [](std::span<const double> z) { return 3.0 - z[0]; };
  CrossEntropyOptions options = Options(2, 43);
  options.samples_per_stage = 100;
  options.budget = 1500;
  options.level_floor = -std::numeric_limits<double>::infinity();
  options.max_adaptive_stages = 15;
  CrossEntropyImportanceSampling estimator(options);
  RunRareEventEstimator(estimator, margin);
  const std::vector<double>& levels = estimator.Levels();
  ASSERT_GE(levels.size(), 10U);
  EXPECT_LT(levels.back(), -1.0);
  for (std::size_t j = 1; j < levels.size(); ++j) EXPECT_LT(levels[j], levels[j - 1]) << "stage " << j;
  EXPECT_GT(estimator.ProposalMean()[0], 4.0);
  EXPECT_NEAR(estimator.ProposalMean()[1], 0.0, 1.0);
  // With the floor at 0 the same stages stop at the boundary.
  options.level_floor = 0.0;
  CrossEntropyImportanceSampling bounded(options);
  RunRareEventEstimator(bounded, margin);
  EXPECT_EQ(bounded.Levels().back(), 0.0);
  EXPECT_LT(bounded.ProposalMean()[0], 4.0);
  options.level_floor = 0.5;
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(CrossEntropyImportanceSampling{options}, std::invalid_argument);
}

TEST(CrossEntropyImportanceSampling, RefusesBadOptionsAndTells) {
  CrossEntropyOptions options = Options(kMaxRareEventDimension + 1, 1);
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(CrossEntropyImportanceSampling{options}, std::invalid_argument);
  options = Options(2, 1);
  options.defensive_weight = 0.0;
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(CrossEntropyImportanceSampling{options}, std::invalid_argument);
  CrossEntropyImportanceSampling estimator(Options(2, 1));
  const long first = estimator.Ask().front().index;
  EXPECT_THROW(estimator.Tell(first, std::nan("")), std::invalid_argument);
  estimator.Tell(first, 1.0);
  EXPECT_THROW(estimator.Tell(first, 1.0), std::invalid_argument);
  EXPECT_THROW(estimator.Tell(first + 5000, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ridgeline::results
