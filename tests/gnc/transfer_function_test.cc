#include "gnc/transfer_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ridgeline::gnc {
namespace {

TEST(TransferFunctionTest, GivenSecondOrderWhenStepThenMatchesAnalyticResponseAndMetrics) {
  // wn^2 / (s^2 + 2 zeta wn s + wn^2): y = 1 - exp(-zeta wn t) (cos wd t + zeta/sqrt(1-zeta^2) sin wd t).
  const double wn = 4.0, zeta = 0.3, wd = wn * std::sqrt(1.0 - zeta * zeta);
  const TransferFunction system{{wn * wn}, {wn * wn, 2.0 * zeta * wn, 1.0}};
  const StepResponse response = ComputeStepResponse(system, 20.0, 1e-3);
  ASSERT_TRUE(response.stable);
  double worst = 0.0;
  for (std::size_t k = 0; k < response.output.size(); ++k) {
    const double t = static_cast<double>(k) * response.time_step_s;
    const double exact =
        1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
    worst = std::max(worst, std::abs(response.output[k] - exact));
  }
  EXPECT_LT(worst, 1e-9);
  const StepResponseMetrics m = ComputeStepMetrics(response);
  EXPECT_NEAR(m.overshoot_percent, 100.0 * std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)), 1e-3);
  EXPECT_NEAR(m.peak_time_s, std::numbers::pi / wd, 1e-3);
  // Successive peaks one damped period apart decay by exp(-2 pi zeta / sqrt(1 - zeta^2)).
  EXPECT_NEAR(m.decay_ratio, std::exp(-2.0 * std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)), 1e-4);
  EXPECT_NEAR(m.oscillation_period_s, 2.0 * std::numbers::pi / wd, 2e-3);
}

TEST(TransferFunctionTest, GivenFirstOrderWhenStepThenRiseAndSettlingAreLogarithms) {
  const double tau = 0.5;
  const StepResponse response = ComputeStepResponse(TransferFunction{{2.0}, {1.0, tau}}, 10.0, 1e-4);
  const StepResponseMetrics m = ComputeStepMetrics(response);
  EXPECT_DOUBLE_EQ(m.final_value, 2.0);
  EXPECT_NEAR(m.rise_time_10_90_s, tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(m.settling_time_2_percent_s, tau * std::log(50.0), 1e-6);
  EXPECT_NEAR(m.settling_time_5_percent_s, tau * std::log(20.0), 1e-6);
  EXPECT_DOUBLE_EQ(m.overshoot_percent, 0.0);
  EXPECT_TRUE(std::isnan(m.peak_time_s));
  EXPECT_TRUE(std::isnan(m.rise_time_0_100_s));  // an exponential never reaches its final value
}

TEST(TransferFunctionTest, RootsOfFactoredPolynomial) {
  // (s + 1)(s + 2)(s^2 + 2 s + 5) = s^4 + 5 s^3 + 13 s^2 + 19 s + 10.
  const auto roots = Roots({10.0, 19.0, 13.0, 5.0, 1.0});
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_NEAR(roots[0].real(), -1.0, 1e-9);
  EXPECT_NEAR(std::abs(roots[0].imag()), 2.0, 1e-9);
  EXPECT_NEAR(roots[2].real(), -1.0, 1e-9);
  EXPECT_NEAR(roots[3].real(), -2.0, 1e-9);
}

TEST(TransferFunctionTest, CloseLoopOfIntegratorIsFirstOrder) {
  // G = 1/s, C = k: T = k / (s + k).
  const TransferFunction closed =
      CloseLoop(TransferFunction{{1.0}, {0.0, 1.0}}, TransferFunction{{3.0}, {1.0}}, TransferFunction{{0.0}, {1.0}});
  ASSERT_EQ(closed.denominator.size(), 2u);
  EXPECT_DOUBLE_EQ(closed.denominator[0] / closed.denominator[1], 3.0);
  EXPECT_DOUBLE_EQ(closed.DcGain(), 1.0);
}

TEST(TransferFunctionTest, UnstableSystemHasNoMetrics) {
  const StepResponse response = ComputeStepResponse(TransferFunction{{1.0}, {-1.0, 1.0}}, 1.0, 1e-3);
  EXPECT_FALSE(response.stable);
  EXPECT_TRUE(std::isnan(ComputeStepMetrics(response).overshoot_percent));
}

}  // namespace
}  // namespace ridgeline::gnc
