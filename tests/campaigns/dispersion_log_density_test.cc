// DispersionLogDensity against independent truth: Boost.Math's univariate
// laws, the bivariate normal log-pdf written out by hand, and the
// normalisation of a Gaussian copula with non-normal marginals on a grid.
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <numbers>

#include "campaigns/dispersion.h"

namespace ridgeline::campaigns {
namespace {

DispersionSpec Law(const std::string& path, DispersionKind kind, double low, double high, double mean = 0.0,
                   double sd = 0.0) {
  DispersionSpec spec;
  spec.path = path;
  spec.kind = kind;
  spec.low = low;
  spec.high = high;
  spec.mean = mean;
  spec.standard_deviation = sd;
  return spec;
}

CorrelationGroup Pair(const std::string& a, const std::string& b, double rho) {
  CorrelationGroup group;
  group.paths = {a, b};
  group.correlation = {{1.0, rho}, {rho, 1.0}};
  group.cholesky = {{1.0, 0.0}, {rho, std::sqrt(1.0 - rho * rho)}};
  return group;
}

double LogDensity(const DispersionSpec& law, const nlohmann::json& value) {
  return DispersionLogDensity({law}, {}, nlohmann::json{{law.path, value}});
}

TEST(DispersionLogDensityTest, GivenEachContinuousLawThenTheLogDensityIsItsClosedForm) {
  const boost::math::normal normal(1.12, 0.05);
  EXPECT_NEAR(LogDensity(Law("a", DispersionKind::kNormal, 0, 0, 1.12, 0.05), 1.2), std::log(pdf(normal, 1.2)), 1e-12);
  EXPECT_NEAR(LogDensity(Law("a", DispersionKind::kUniform, 0.4, 0.6), 0.45), -std::log(0.2), 1e-12);
  EXPECT_EQ(LogDensity(Law("a", DispersionKind::kUniform, 0.4, 0.6), 0.61), -std::numeric_limits<double>::infinity());
  const double mass = cdf(normal, 1.3) - cdf(normal, 1.0);
  EXPECT_NEAR(LogDensity(Law("a", DispersionKind::kTruncatedNormal, 1.0, 1.3, 1.12, 0.05), 1.2),
              std::log(pdf(normal, 1.2) / mass), 1e-12);
  // log_uniform on [1, 100]: density 1 / (x ln 100).
  EXPECT_NEAR(LogDensity(Law("a", DispersionKind::kLogUniform, 1.0, 100.0), 5.0), -std::log(5.0 * std::log(100.0)),
              1e-12);
}

TEST(DispersionLogDensityTest, GivenDiscreteLawsThenTheLogPmfIsTheirProbability) {
  EXPECT_NEAR(LogDensity(Law("n", DispersionKind::kIntegerUniform, 2, 5), 3), std::log(0.25), 1e-15);
  EXPECT_EQ(LogDensity(Law("n", DispersionKind::kIntegerUniform, 2, 5), 3.5), -std::numeric_limits<double>::infinity());
  DispersionSpec choice = Law("c", DispersionKind::kChoice, 0, 0);
  choice.values = {0.3, 0.48, 0.3};
  choice.weights = {1.0, 3.0, 1.0};
  EXPECT_NEAR(LogDensity(choice, 0.3), std::log(2.0 / 5.0), 1e-15);  // equal candidates add up
  EXPECT_NEAR(LogDensity(choice, 0.48), std::log(3.0 / 5.0), 1e-15);
  DispersionSpec csv = Law("h", DispersionKind::kCsv, 0, 0);
  csv.values = {10.0, 20.0, 20.0, 40.0};
  csv.pick = "flight";
  EXPECT_EQ(LogDensity(csv, 20.0), 0.0);  // the flight index fixes the row
  csv.pick = "random";
  EXPECT_NEAR(LogDensity(csv, 20.0), std::log(0.5), 1e-15);
  EXPECT_NEAR(LogDensity(csv, 40.0), std::log(0.25), 1e-15);
}

TEST(DispersionLogDensityTest, GivenTwoNormalsInAGaussianCopulaThenTheLogDensityIsTheBivariateNormalLogPdf) {
  const double rho = -0.7;
  const std::vector<DispersionSpec> laws = {Law("a", DispersionKind::kNormal, 0, 0, 1.0, 2.0),
                                            Law("b", DispersionKind::kNormal, 0, 0, -3.0, 0.5)};
  for (const auto& [x, y] : {std::pair{1.0, -3.0}, std::pair{4.2, -2.1}, std::pair{-2.0, -3.9}}) {
    const double s = (x - 1.0) / 2.0;
    const double t = (y + 3.0) / 0.5;
    const double expected = -std::log(2.0 * std::numbers::pi * 2.0 * 0.5 * std::sqrt(1.0 - rho * rho)) -
                            (s * s - 2.0 * rho * s * t + t * t) / (2.0 * (1.0 - rho * rho));
    EXPECT_NEAR(DispersionLogDensity(laws, {Pair("a", "b", rho)}, {{"a", x}, {"b", y}}), expected, 1e-12);
  }
}

TEST(DispersionLogDensityTest, GivenACopulaOfNonNormalMarginalsThenItsDensityIntegratesToOneOnAGrid) {
  // uniform [0, 2] and log_uniform [1, e] with normal-score correlation 0.5.
  const std::vector<DispersionSpec> laws = {Law("a", DispersionKind::kUniform, 0.0, 2.0),
                                            Law("b", DispersionKind::kLogUniform, 1.0, std::exp(1.0))};
  const std::vector<CorrelationGroup> groups = {Pair("a", "b", 0.5)};
  const int n = 800;
  const double dx = 2.0 / n;
  const double dy = std::expm1(1.0) / n;
  double integral = 0.0;
  double independent = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const nlohmann::json at = {{"a", (i + 0.5) * dx}, {"b", 1.0 + (j + 0.5) * dy}};
      integral += std::exp(DispersionLogDensity(laws, groups, at)) * dx * dy;
      independent += std::exp(DispersionLogDensity(laws, {}, at)) * dx * dy;
    }
  }
  // Midpoint rule: the copula density grows without bound at two corners
  // (integrably), which leaves an error of order 1e-3 on 800^2 cells.
  EXPECT_NEAR(integral, 1.0, 2e-3);
  EXPECT_NEAR(independent, 1.0, 1e-6);  // the midpoint rule on 1 / x: h^2 / 24 (1 - e^-2) ~ 2e-7
  // The copula term moves the density: at the low corner it is above the product's.
  const nlohmann::json corner = {{"a", 0.01}, {"b", 1.001}};
  EXPECT_GT(DispersionLogDensity(laws, groups, corner), DispersionLogDensity(laws, {}, corner) + 0.5);
}

TEST(DispersionLogDensityTest, GivenAValueOutsideItsSupportThenTheSupportProblemNamesTheInterval) {
  const DispersionSpec law = Law("a", DispersionKind::kUniform, 0.4, 0.6);
  EXPECT_EQ(DispersionSupportProblem(law, 0.5), "");
  EXPECT_EQ(DispersionSupportProblem(law, 0.7), "expected a number in [0.4, 0.6] (uniform)");
  EXPECT_NE(DispersionSupportProblem(law, "x"), "");
  DispersionSpec choice = Law("c", DispersionKind::kChoice, 0, 0);
  choice.values = {"pid", "cascade"};
  EXPECT_EQ(DispersionSupportProblem(choice, "pid"), "");
  EXPECT_EQ(DispersionSupportProblem(choice, "lqr"), "expected one of \"pid\", \"cascade\" (choice)");
}

}  // namespace
}  // namespace ridgeline::campaigns
