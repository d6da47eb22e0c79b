// CMA-ES as an ask/tell search: it converges to the known minimiser of a
// quadratic, walks past a linear failure boundary, does not depend on the
// order of tells, and refuses bad options.
#include "results/cma_es_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include "rare_event_testing.h"
#include "test_support/rare_event_cases.h"

namespace ridgeline::results {
namespace {

CmaEsOptions Options(int d, long budget) {
  CmaEsOptions options;
  options.dimension = d;
  options.seed = 11;
  options.budget = budget;
  return options;
}

TEST(CmaEsSearch, DefaultPopulationIsFourPlusThreeLogD) {
  EXPECT_EQ(CmaEsDefaultPopulation(1), 4);
  EXPECT_EQ(CmaEsDefaultPopulation(5), 8);    // 3 ln 5 = 4.83
  EXPECT_EQ(CmaEsDefaultPopulation(10), 10);  // 3 ln 10 = 6.91
  CmaEsSearch search(Options(5, 100));
  EXPECT_EQ(search.Ask().size(), 8U);
}

TEST(CmaEsSearch, ConvergesToTheMinimiserOfAShiftedQuadratic) {
  // g(z) = |z - a|^2 - 1 with a = (2, -1, 0.5, 3, -2): the minimum is at a.
  const double a[5] = {2.0, -1.0, 0.5, 3.0, -2.0};
  const auto margin = [&](std::span<const double> z) {
    double sum = -1.0;
    for (int k = 0; k < 5; ++k) sum += (z[k] - a[k]) * (z[k] - a[k]);
    return sum;
  };
  CmaEsSearch search(Options(5, 4000));
  const RareEventEstimate result = RunRareEventEstimator(search, margin);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(search.Mean()[k], a[k], 1e-3) << "coordinate " << k;
  EXPECT_LT(search.StepSize(), 1e-3);
  EXPECT_GT(result.failures, 0);
  EXPECT_EQ(result.evaluations, 4000);  // 500 whole generations of 8
  EXPECT_EQ(search.Generations(), 500);
  EXPECT_EQ(result.probability, 0.0);  // a search estimates nothing
  EXPECT_TRUE(search.Finished());
}

TEST(CmaEsSearch, WalksPastALinearFailureBoundary) {
  // g = 3 - z_1: the first failure lies beyond 3 sigma, and the margin is unbounded below.
  CmaEsSearch search(Options(2, 600));
  const RareEventEstimate result = RunRareEventEstimator(search, [](std::span<const double> z) { return 3.0 - z[0]; });
  EXPECT_GT(result.failures, 0);
  EXPECT_GT(search.Mean()[0], 10.0);
}

TEST(CmaEsSearch, ResultDoesNotDependOnTheOrderOfTells) {
  const test_support::RareEventCase limit_state = test_support::LinearCase(3, 1e-4);
  CmaEsSearch forward(Options(3, 300));
  RunRareEventEstimator(forward, limit_state.margin);
  CmaEsSearch reversed(Options(3, 300));
  RunShuffled(reversed, limit_state, 0);
  CmaEsSearch shuffled(Options(3, 300));
  RunShuffled(shuffled, limit_state, 5);
  ExpectSameEstimate(forward.Result(), reversed.Result());
  ExpectSameEstimate(forward.Result(), shuffled.Result());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(forward.Mean()[k], reversed.Mean()[k]);
    EXPECT_EQ(forward.Mean()[k], shuffled.Mean()[k]);
  }
}

TEST(CmaEsSearch, RefusesBadOptionsAndTells) {
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(CmaEsSearch{Options(0, 100)}, std::invalid_argument);
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(CmaEsSearch{Options(5, 7)}, std::invalid_argument);  // below one generation of 8
  CmaEsOptions options = Options(2, 100);
  options.population = 1;
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(CmaEsSearch{options}, std::invalid_argument);
  options = Options(2, 100);
  options.initial_step = 0.0;
  // cppcheck-suppress unusedScopedObject ; constructed to see it refuse the options
  EXPECT_THROW(CmaEsSearch{options}, std::invalid_argument);
  CmaEsSearch search(Options(2, 100));
  const long first = search.Ask().front().index;
  EXPECT_THROW(search.Tell(first, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  search.Tell(first, 1.0);
  EXPECT_THROW(search.Tell(first, 1.0), std::invalid_argument);
  EXPECT_THROW(search.Tell(first + 1000, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ridgeline::results
