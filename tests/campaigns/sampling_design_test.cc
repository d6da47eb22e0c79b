#include "campaigns/sampling_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <set>

#include "campaigns/dispersion.h"

namespace ridgeline::campaigns {
namespace {

/// Points 0..2^m-1 of a 1-D coordinate put one point in each interval [j 2^-m, (j+1) 2^-m).
template <class Coordinate>
bool OnePerInterval(int m, Coordinate coordinate) {
  std::set<std::uint64_t> cells;
  const std::uint32_t count = 1U << m;
  for (std::uint32_t k = 0; k < count; ++k) cells.insert(static_cast<std::uint64_t>(coordinate(k) * count));
  return cells.size() == count;
}

TEST(SamplingDesignTest, EveryDimensionOfTheSobolTableIsStratifiedInBinaryIntervals) {
  // Sobol's construction makes each 1-D projection a (0, m, 1)-net for every m (Joe and Kuo 2008).
  for (int dimension = 0; dimension < kMaxSobolDimensions; ++dimension) {
    for (int m = 1; m <= 12; ++m) {
      EXPECT_TRUE(OnePerInterval(m, [&](std::uint32_t k) { return SobolBits(k, dimension) * 0x1.0p-32; }))
          << "dimension " << dimension << ", m " << m;
      EXPECT_TRUE(OnePerInterval(m, [&](std::uint32_t k) { return ScrambledSobol(11, k, dimension); }))
          << "scrambled dimension " << dimension << ", m " << m;
    }
  }
}

TEST(SamplingDesignTest, TheFirstTwoSobolDimensionsFormAZeroMTwoNet) {
  // Dimensions 1 and 2 (x, and the polynomial x + 1) are a (0, m, 2)-net: every
  // elementary box 2^-a x 2^-(m-a) holds exactly one of the first 2^m points,
  // before and after the linear matrix scramble with digital shift.
  for (const bool scrambled : {false, true}) {
    for (int m = 1; m <= 10; ++m) {
      for (int a = 0; a <= m; ++a) {
        std::set<std::pair<std::uint64_t, std::uint64_t>> boxes;
        for (std::uint32_t k = 0; k < (1U << m); ++k) {
          const double x = scrambled ? ScrambledSobol(5, k, 0) : SobolBits(k, 0) * 0x1.0p-32;
          const double y = scrambled ? ScrambledSobol(5, k, 1) : SobolBits(k, 1) * 0x1.0p-32;
          boxes.insert(
              {static_cast<std::uint64_t>(std::ldexp(x, a)), static_cast<std::uint64_t>(std::ldexp(y, m - a))});
        }
        EXPECT_EQ(boxes.size(), 1U << m) << "m " << m << ", a " << a << (scrambled ? ", scrambled" : "");
      }
    }
  }
}

TEST(SamplingDesignTest, SobolPointsAreTheXorOfTheTableDirectionNumbers) {
  // m_1 = 1 in every dimension: point 1 is 1/2; point 2 is m_2 / 4 (dimension 2: m_2 = 3 -> 3/4;
  // dimension 3: m = 1 3 -> 3/4; dimension 4: 1 3 1 -> 3/4, point 4 = m_3 / 8 = 1/8).
  for (int dimension = 0; dimension < kMaxSobolDimensions; ++dimension) EXPECT_EQ(SobolBits(1, dimension), 1U << 31);
  EXPECT_EQ(SobolBits(2, 0), 1U << 30);
  EXPECT_EQ(SobolBits(2, 1), 3U << 30);
  EXPECT_EQ(SobolBits(3, 1), (1U << 31) ^ (3U << 30));
  EXPECT_EQ(SobolBits(4, 3), 1U << 29);
  EXPECT_THROW(SobolBits(1, kMaxSobolDimensions), std::invalid_argument);
}

TEST(SamplingDesignTest, PermuteIndexIsABijection) {
  for (const std::uint64_t count : {1ULL, 2ULL, 3ULL, 7ULL, 64ULL, 1000ULL, 4097ULL}) {
    std::set<std::uint64_t> images;
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t image = PermuteIndex(0x1234, count, k);
      ASSERT_LT(image, count);
      images.insert(image);
    }
    EXPECT_EQ(images.size(), count);
  }
}

TEST(SamplingDesignTest, LatinHypercubePutsOneFlightInEachStratumOfEveryFactor) {
  for (const std::uint64_t count : {1ULL, 5ULL, 100ULL, 1001ULL}) {
    for (const std::string factor : {"mission.speed_m_s", "vehicle.mass_kg"}) {
      std::set<std::uint64_t> strata;
      for (std::uint64_t k = 0; k < count; ++k) {
        const double u = LatinHypercube(3, count, k, factor);
        ASSERT_GT(u, 0.0);
        ASSERT_LT(u, 1.0);
        strata.insert(static_cast<std::uint64_t>(u * static_cast<double>(count)));
      }
      EXPECT_EQ(strata.size(), count) << factor << " over " << count;
    }
  }
  // Two factors get different permutations.
  int same = 0;
  for (std::uint64_t k = 0; k < 100; ++k) {
    same += static_cast<int>(LatinHypercube(3, 100, k, "a") * 100) ==
            static_cast<int>(LatinHypercube(3, 100, k, "b") * 100);
  }
  EXPECT_LT(same, 10);
}

TEST(SamplingDesignTest, SaltelliRowsShareAAndBAsLaidOut) {
  // Flight r (d + 2) + m: m = 0 row r of A, 1 row r of B, 2 + i A with column i of B.
  const int d = 3;
  for (std::uint64_t r = 0; r < 8; ++r) {
    const std::vector<double> a = SaltelliCoordinates(9, d, r * 5), b = SaltelliCoordinates(9, d, r * 5 + 1);
    for (int i = 0; i < d; ++i) {
      const std::vector<double> ab = SaltelliCoordinates(9, d, r * 5 + 2 + static_cast<std::uint64_t>(i));
      for (int j = 0; j < d; ++j) {
        EXPECT_EQ(ab[static_cast<std::size_t>(j)],
                  j == i ? b[static_cast<std::size_t>(j)] : a[static_cast<std::size_t>(j)]);
      }
      EXPECT_NE(a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)]);
    }
  }
}

TEST(SamplingDesignTest, MorrisStepsMoveOneFactorByHalfTheRange) {
  const int d = 4;
  for (std::uint64_t t = 0; t < 20; ++t) {
    const MorrisTrajectory trajectory = MorrisTrajectoryOf(2, d, t);
    std::set<int> moved(trajectory.order.begin(), trajectory.order.end());
    EXPECT_EQ(moved.size(), static_cast<std::size_t>(d));
    for (int s = 1; s <= d; ++s) {
      const std::vector<double> before = MorrisCoordinates(2, d, t * (d + 1) + static_cast<std::uint64_t>(s) - 1);
      const std::vector<double> after = MorrisCoordinates(2, d, t * (d + 1) + static_cast<std::uint64_t>(s));
      for (int i = 0; i < d; ++i) {
        const double change = after[static_cast<std::size_t>(i)] - before[static_cast<std::size_t>(i)];
        EXPECT_DOUBLE_EQ(std::fabs(change), i == trajectory.order[static_cast<std::size_t>(s) - 1] ? 0.5 : 0.0);
      }
    }
  }
}

/// Mean over flights 0..n-1 of prod_i (1 + c (u_i - 1/2)) for the uniform
/// dispersions x0..x4 on [0, 1], drawn with `design`; exact mean 1.
double ProductMean(SamplingDesign design, std::uint64_t seed, int n) {
  constexpr double kC = 1.0;
  std::vector<DispersionSpec> dispersions(5);
  for (std::size_t i = 0; i < dispersions.size(); ++i) {
    dispersions[i].path = "x" + std::to_string(i);
    dispersions[i].low = 0.0;
    dispersions[i].high = 1.0;
  }
  const std::vector<std::string> factors = DesignFactors(dispersions);
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto flight = static_cast<std::uint64_t>(k);
    const nlohmann::json values =
        design == SamplingDesign::kRandom
            ? DrawAllDispersions(dispersions, {}, seed, flight)
            : DispersionsAtCoordinates(dispersions, {}, DesignCoordinates(design, seed, n, factors, flight), flight);
    double product = 1.0;
    for (const std::string& factor : factors) product *= 1.0 + kC * (values[factor].get<double>() - 0.5);
    sum += product;
  }
  return sum / n;
}

/// Variance of the campaign mean over `campaigns` seeds.
double VarianceOfMean(SamplingDesign design, int n, int campaigns) {
  double sum = 0.0, squares = 0.0;
  for (int s = 0; s < campaigns; ++s) {
    const double mean = ProductMean(design, 1000 + static_cast<std::uint64_t>(s), n);
    sum += mean;
    squares += (mean - 1.0) * (mean - 1.0);
  }
  (void)sum;
  return squares / campaigns;  // about the known mean 1
}

TEST(SamplingDesignTest, CampaignMeanVarianceOfLhsAndSobolBeatsRandomOnAProductIntegrand) {
  // Var of the random-draw mean of prod (1 + (u_i - 1/2)) over n flights: ((13/12)^5 - 1) / n.
  constexpr int kCampaigns = 60;
  const double analytic_random = (std::pow(13.0 / 12.0, 5) - 1.0);
  std::cout
      << "| flights N | random: N Var | random: analytic N Var | lhs: N Var | sobol: N Var |\n|---|---|---|---|---|\n";
  for (const int n : {64, 256, 1024}) {
    const double random = VarianceOfMean(SamplingDesign::kRandom, n, kCampaigns);
    const double lhs = VarianceOfMean(SamplingDesign::kLhs, n, kCampaigns);
    const double sobol = VarianceOfMean(SamplingDesign::kSobol, n, kCampaigns);
    std::cout << std::setprecision(3) << "| " << n << " | " << random * n << " | " << analytic_random << " | "
              << lhs * n << " | " << sobol * n << " |\n";
    // 60 campaigns: the random estimate is within a factor 0.6..1.5 of the truth (chi-square 60 dof, > 99.8 %).
    EXPECT_GT(random * n, 0.6 * analytic_random);
    EXPECT_LT(random * n, 1.5 * analytic_random);
    // LHS keeps only the non-additive part ((13/12)^5 - 1 - 5/12 of 0.49); Sobol far less.
    EXPECT_LT(lhs, 0.4 * random);
    EXPECT_LT(sobol, 0.05 * random);
  }
}

}  // namespace
}  // namespace ridgeline::campaigns
