#include "core/random_stream.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace ridgeline {
namespace {

TEST(RandomStreamTest, SameKeyGivesSameSequence) {
  RandomStream a(42, 7, "sensors.imu");
  RandomStream b(42, 7, "sensors.imu");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomStreamTest, SeedIndexAndNameEachChangeTheStream) {
  const std::uint64_t base = RandomStream(42, 7, "sensors.imu").NextU64();
  EXPECT_NE(base, RandomStream(43, 7, "sensors.imu").NextU64());
  EXPECT_NE(base, RandomStream(42, 8, "sensors.imu").NextU64());
  EXPECT_NE(base, RandomStream(42, 7, "sensors.baro").NextU64());
}

// Reference outputs of the published generators (Vigna and Blackman,
// prng.di.unimi.it), computed by this independent Python implementation:
//
//   M = (1 << 64) - 1
//   def splitmix64(state):
//       state = (state + 0x9E3779B97F4A7C15) & M
//       z = state
//       z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
//       z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
//       return state, z ^ (z >> 31)
//   def rotl(x, k): return ((x << k) | (x >> (64 - k))) & M
//   def xoshiro256starstar(s):
//       r = (rotl((s[1] * 5) & M, 7) * 9) & M
//       t = (s[1] << 17) & M
//       s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3]; s[2] ^= t; s[3] = rotl(s[3], 45)
//       return r
//   def fnv1a(data):
//       h = 0xCBF29CE484222325
//       for c in data: h = ((h ^ c) * 0x100000001B3) & M
//       return h
//
// The implementation itself is checked against published vectors: SplitMix64
// from seed 1234567 gives 6457827717110365317, 3203168211198807973,
// 9817491932198370423, 4593380528125082431 (the sequence widely quoted for
// it), and xoshiro256** from the state {1, 2, 3, 4} gives 11520, 0,
// 1509978240, 1215971899390074240 (the reference C code's first outputs);
// FNV-1a 64 of "", "a" and "foobar" are the FNV reference values.
TEST(RandomStreamTest, GivenKeyThenTheStateIsSplitMix64AndTheOutputsAreXoshiro256StarStar) {
  // RandomStream(key) seeds its four words with SplitMix64 from `key`, so the
  // stream of key 1234567 runs xoshiro256** from the state {6457827717110365317,
  // 3203168211198807973, 9817491932198370423, 4593380528125082431}.
  // Catches any change of seeding, rotation, shift or multiplier.
  RandomStream stream(1234567ULL);
  EXPECT_EQ(stream.NextU64(), 0x30A3A1C363600467ULL);
  EXPECT_EQ(stream.NextU64(), 0x19405F0F579929CAULL);
  EXPECT_EQ(stream.NextU64(), 0x115BEAAC046DDBD9ULL);
  EXPECT_EQ(stream.NextU64(), 0xEB17CAF48F27D7F6ULL);
}

// One pinned stream, so that a change of the key derivation or of the
// generator across builds or platforms is seen (the determinism suite only
// compares runs of one binary). StreamKey(seed, k, name) =
//   mix(mix(mix(seed ^ 0x52494447454C494E) ^ mix(k + 0x632BE59BD9B4E019)) ^ fnv1a(name)),
// mix(v) = the first SplitMix64 output from state v; by the Python above.
TEST(RandomStreamTest, GivenCampaignSeedFlightAndNameThenTheStreamIsPinned) {
  EXPECT_EQ(StreamKey(42, 7, "sensors.imu"), 0x13C2DD72107E8899ULL);
  RandomStream stream(42, 7, "sensors.imu");
  EXPECT_EQ(stream.NextU64(), 0xC84F1AC8454328DCULL);
  EXPECT_EQ(stream.NextU64(), 0x35DC5CF2AD487E84ULL);
  RandomStream uniform(42, 7, "sensors.imu");
  EXPECT_EQ(uniform.Uniform(), 0.7824570406858241);  // (0xC84F1AC8454328DC >> 11) 2^-53, exact
}

TEST(RandomStreamTest, UniformAndNormalMomentsMatchTheirDistributions) {
  // 200k draws: standard errors are 0.0006 (uniform mean), 0.0022 (normal
  // mean) and 0.0032 (normal variance); tolerances are about 5 of them.
  RandomStream stream(1, 2, "moments");
  const int n = 200000;
  double uniform_sum = 0.0, normal_sum = 0.0, normal_square = 0.0, normal_fourth = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = stream.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    uniform_sum += u;
    const double z = stream.Normal();
    normal_sum += z;
    normal_square += z * z;
    normal_fourth += z * z * z * z;
  }
  EXPECT_NEAR(uniform_sum / n, 0.5, 0.003);
  EXPECT_NEAR(normal_sum / n, 0.0, 0.011);
  EXPECT_NEAR(normal_square / n, 1.0, 0.016);
  EXPECT_NEAR(normal_fourth / n, 3.0, 0.1);  // kurtosis of a normal
}

// The normal sampler against the exact distribution function
// Phi(z) = erfc(-z / sqrt 2) / 2: Kolmogorov-Smirnov distance over 10^6 draws
// (the 0.1 % critical value is 1.95 / sqrt(n) = 0.00195), and the tails the
// ziggurat samples separately (beyond its base strip edge r = 3.6542 and far
// out at 4.5), counted within 5 standard deviations of their expectations.
TEST(RandomStreamTest, GivenAMillionNormalDrawsThenTheirDistributionFunctionIsPhiWithinTheKolmogorovBound) {
  RandomStream stream(20261216, 3, "normal.ks");
  const int n = 1000000;
  std::vector<double> draws(n);
  for (double& z : draws) z = stream.Normal();
  std::sort(draws.begin(), draws.end());
  double distance = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = 0.5 * std::erfc(-draws[static_cast<std::size_t>(i)] / std::numbers::sqrt2);
    distance = std::max({distance, phi - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - phi});
  }
  EXPECT_LT(distance, 1.95 / std::sqrt(static_cast<double>(n))) << "Kolmogorov distance";
}

TEST(RandomStreamTest, GivenManyNormalDrawsThenTheTailsBeyondTheZigguratBaseHaveTheirExactProbability) {
  RandomStream stream(20261216, 4, "normal.tail");
  constexpr long n = 4000000;
  const double base_edge = 3.6541528853610088;
  long beyond_base = 0, beyond_far = 0, negative_beyond_base = 0;
  for (long i = 0; i < n; ++i) {
    const double z = stream.Normal();
    if (std::abs(z) > base_edge) ++beyond_base;
    if (z < -base_edge) ++negative_beyond_base;
    if (std::abs(z) > 4.5) ++beyond_far;
  }
  const auto expect_count = [](long count, double probability) {
    const double expected = probability * static_cast<double>(n);
    EXPECT_NEAR(static_cast<double>(count), expected, 5.0 * std::sqrt(expected)) << "P = " << probability;
  };
  expect_count(beyond_base, std::erfc(base_edge / std::numbers::sqrt2));  // 2.58e-4
  expect_count(negative_beyond_base, 0.5 * std::erfc(base_edge / std::numbers::sqrt2));
  expect_count(beyond_far, std::erfc(4.5 / std::numbers::sqrt2));  // 6.8e-6
}

// The same sampler in 200 bins of width 0.05 on [-5, 5] plus the two tails,
// against Phi: Pearson's chi-square below its 0.1 % critical value
// (Wilson-Hilferty). Finer than the Kolmogorov distance: an error confined to
// the ziggurat's wedges (0.7 % of the mass, at the layer edges) shows here.
TEST(RandomStreamTest, GivenManyNormalDrawsThenTheirHistogramPassesPearsonsChiSquareAgainstPhi) {
  RandomStream stream(20261216, 5, "normal.histogram");
  constexpr long n = 4000000;
  const int bins = 200;
  const double low = -5.0, width = 0.05;
  std::vector<long> counts(bins + 2, 0);  // [0] below low, [bins + 1] above the last bin
  for (long i = 0; i < n; ++i) {
    const double z = stream.Normal();
    const double position = std::floor((z - low) / width);
    const int bin = position < 0.0 ? 0 : position >= bins ? bins + 1 : static_cast<int>(position) + 1;
    ++counts[static_cast<std::size_t>(bin)];
  }
  const auto phi = [](double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); };
  double chi_square = 0.0;
  for (int bin = 0; bin < bins + 2; ++bin) {
    const double from = bin == 0 ? -std::numeric_limits<double>::infinity() : low + (bin - 1) * width;
    const double to = bin == bins + 1 ? std::numeric_limits<double>::infinity() : low + bin * width;
    const double expected = (phi(to) - phi(from)) * static_cast<double>(n);
    const double difference = static_cast<double>(counts[static_cast<std::size_t>(bin)]) - expected;
    chi_square += difference * difference / expected;
  }
  const double dof = bins + 1;
  const double term = 2.0 / (9.0 * dof);
  const double critical = dof * std::pow(1.0 - term + 3.0902 * std::sqrt(term), 3);  // 99.9 % quantile
  EXPECT_LT(chi_square, critical) << "chi-square " << chi_square;
}

}  // namespace
}  // namespace ridgeline
