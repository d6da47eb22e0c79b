#include "results/sensitivity_indices.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/random_stream.h"

namespace ridgeline::results {
namespace {

using Model = std::function<double(const std::vector<double>&)>;

/// Independent uniform rows of A and B on [0, 1]^d and the model at A, B and every A_B^i.
SobolIndices Indices(const Model& model, int d, int n, int bootstrap) {
  RandomStream stream(42, 0, "test.sobol_rows");
  std::vector<double> f_a, f_b;
  std::vector<std::vector<double>> f_ab(static_cast<std::size_t>(d));
  for (int r = 0; r < n; ++r) {
    std::vector<double> a(static_cast<std::size_t>(d)), b(static_cast<std::size_t>(d));
    for (double& value : a) value = stream.Uniform();
    for (double& value : b) value = stream.Uniform();
    f_a.push_back(model(a));
    f_b.push_back(model(b));
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::vector<double> ab = a;
      ab[i] = b[i];
      f_ab[i].push_back(model(ab));
    }
  }
  return EstimateSobolIndices(f_a, f_b, f_ab, bootstrap, 7);
}

double Ishigami(const std::vector<double>& u) {
  constexpr double kA = 7.0, kB = 0.1;
  const double x1 = -M_PI + 2 * M_PI * u[0], x2 = -M_PI + 2 * M_PI * u[1], x3 = -M_PI + 2 * M_PI * u[2];
  return std::sin(x1) + kA * std::sin(x2) * std::sin(x2) + kB * std::pow(x3, 4) * std::sin(x1);
}

TEST(SensitivityIndicesTest, IshigamiIndicesFromRandomRowsLieInTheirIntervals) {
  // Analytic (a = 7, b = 0.1): S1 = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437.
  const SobolIndices indices = Indices(Ishigami, 3, 20000, 300);
  const double first[] = {0.3139, 0.4424, 0.0}, total[] = {0.5576, 0.4424, 0.2437};
  // V(Y) = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2 = 13.8446.
  EXPECT_NEAR(indices.variance, 13.8446, 0.3);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(indices.first_order[i].low, first[i]) << i;
    EXPECT_GE(indices.first_order[i].high, first[i]) << i;
    EXPECT_LE(indices.total[i].low, total[i]) << i;
    EXPECT_GE(indices.total[i].high, total[i]) << i;
    EXPECT_LT(indices.first_order[i].high - indices.first_order[i].low, 0.1) << i;
    EXPECT_LT(indices.total[i].high - indices.total[i].low, 0.1) << i;
  }
}

TEST(SensitivityIndicesTest, LinearModelIndicesAreTheShareOfEachTermsVariance) {
  // Y = x1 + 2 x2 + 3 x3, x_i ~ U(0, 1): V_i = c_i^2 / 12, S_i = S_Ti = c_i^2 / 14.
  const SobolIndices indices =
      Indices([](const std::vector<double>& x) { return x[0] + 2 * x[1] + 3 * x[2]; }, 3, 10000, 300);
  for (std::size_t i = 0; i < 3; ++i) {
    const double expected = static_cast<double>((i + 1) * (i + 1)) / 14.0;
    EXPECT_LE(indices.first_order[i].low, expected) << i;
    EXPECT_GE(indices.first_order[i].high, expected) << i;
    EXPECT_LE(indices.total[i].low, expected) << i;
    EXPECT_GE(indices.total[i].high, expected) << i;
  }
}

TEST(SensitivityIndicesTest, AnOutputFarFromZeroHasTheIndicesOfTheSameOutputAboutZero) {
  // Indices are shift-invariant: Y = 1000 + x1 + 2 x2 + 3 x3 still has S_i = c_i^2 / 14
  // (an uncentred f_B (f_{A_B^i} - f_A) estimate is off by 1000 mean(f_{A_B^i} - f_A) / V).
  const SobolIndices indices =
      Indices([](const std::vector<double>& x) { return 1000.0 + x[0] + 2 * x[1] + 3 * x[2]; }, 3, 10000, 300);
  for (std::size_t i = 0; i < 3; ++i) {
    const double expected = static_cast<double>((i + 1) * (i + 1)) / 14.0;
    EXPECT_LE(indices.first_order[i].low, expected) << i;
    EXPECT_GE(indices.first_order[i].high, expected) << i;
    EXPECT_LT(indices.first_order[i].high - indices.first_order[i].low, 0.1) << i;
  }
}

TEST(SensitivityIndicesTest, BootstrapIsSeededAndAConstantOutputIsRefused) {
  const Model linear = [](const std::vector<double>& x) { return x[0] + x[1]; };
  const SobolIndices once = Indices(linear, 2, 200, 50), again = Indices(linear, 2, 200, 50);
  EXPECT_EQ(once.total[0].low, again.total[0].low);
  EXPECT_EQ(once.first_order[1].high, again.first_order[1].high);
  const SobolIndices points = Indices(linear, 2, 200, 0);
  EXPECT_EQ(points.total[0].low, points.total[0].value);
  EXPECT_THROW(EstimateSobolIndices({1, 1, 1}, {1, 1, 1}, {{1, 1, 1}}, 10, 1), std::invalid_argument);
  EXPECT_THROW(EstimateSobolIndices({1, 2}, {1, 2, 3}, {{1, 1}}, 10, 1), std::invalid_argument);
}

TEST(SensitivityIndicesTest, MorrisStatisticsOfKnownEffects) {
  // Effects 2, -2, 2, -2: mu 0, mu* 2, sigma = sqrt(16/3).
  const std::vector<ElementaryEffectStatistics> statistics = MorrisStatistics({{2, -2, 2, -2}, {0, 0, 0, 0}}, 100, 3);
  EXPECT_DOUBLE_EQ(statistics[0].mu, 0.0);
  EXPECT_DOUBLE_EQ(statistics[0].mu_star.value, 2.0);
  EXPECT_DOUBLE_EQ(statistics[0].mu_star.low, 2.0);  // every resample of |EE| = 2 gives 2
  EXPECT_NEAR(statistics[0].sigma, std::sqrt(16.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(statistics[1].mu_star.value, 0.0);
  EXPECT_THROW(MorrisStatistics({{1, 2}, {1}}, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ridgeline::results
