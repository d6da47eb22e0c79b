#include "results/rare_event_estimate.h"

#include <gtest/gtest.h>

#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rare_event_testing.h"
#include "test_support/rare_event_cases.h"

namespace ridgeline::results {
namespace {

// z_{0.95} and z_{0.975} (published normal table values).
constexpr double kZ95 = 1.6448536269514722;
constexpr double kZ975 = 1.959963984540054;

TEST(RareEventEstimate, LogNormalIntervalAndPlainMonteCarloEquivalent) {
  const RareEventEstimate estimate = ConvergedEstimate(1e-5, 0.2, 10'000);
  const double s = std::sqrt(std::log1p(0.04));
  EXPECT_NEAR(estimate.lower, 1e-5 * std::exp(-kZ975 * s), 1e-17);
  EXPECT_NEAR(estimate.upper, 1e-5 * std::exp(kZ975 * s), 1e-17);
  EXPECT_NEAR(RareEventBound(estimate, 0.95, true), 1e-5 * std::exp(kZ95 * s), 1e-17);
  // (1 - p) / (p CoV^2) = 0.99999 / 4e-7.
  EXPECT_NEAR(estimate.plain_mc_evaluations, 2'499'975.0, 1e-6);
  EXPECT_NEAR(estimate.variance_reduction, 249.9975, 1e-9);
  EXPECT_THROW(RareEventBound(estimate, 1.0, true), std::invalid_argument);
}

TEST(RareEventEstimate, NothingSeenBoundsNothing) {
  RareEventEstimate estimate;
  estimate.cov = std::numeric_limits<double>::infinity();
  estimate.evaluations = 100;
  CompleteRareEventEstimate(&estimate);
  EXPECT_EQ(estimate.lower, 0.0);
  EXPECT_EQ(estimate.upper, 1.0);
  EXPECT_EQ(estimate.plain_mc_evaluations, 0.0);
  EXPECT_EQ(estimate.variance_reduction, 0.0);
}

// The tests' exact failure probabilities against Boost's incomplete gamma and
// published normal tail values.
TEST(RareEventCases, ExactProbabilitiesAgreeWithIndependentValues) {
  EXPECT_NEAR(test_support::NormalUpperTail(3.0), 1.3498980316301e-3, 1e-15);
  EXPECT_NEAR(test_support::NormalUpperTail(5.0), 2.8665157187919e-7, 1e-19);
  for (const int d : {1, 2, 3, 5, 10, 20}) {
    for (const double x : {0.5, 4.0, 20.0}) {
      EXPECT_NEAR(test_support::UpperRegularizedGammaHalfInteger(d, x) / boost::math::gamma_q(0.5 * d, x), 1.0, 1e-12)
          << "d " << d << " x " << x;
    }
  }
  EXPECT_NEAR(test_support::LinearCase(5, 1e-6).exact, 1e-6, 1e-15);
  EXPECT_NEAR(test_support::SphereCase(10, 1e-6).exact, 1e-6, 1e-15);
  EXPECT_NEAR(test_support::HalfSpacesCase(5, 3, 1e-5).exact, 1e-5, 1e-15);
}

}  // namespace
}  // namespace ridgeline::results
