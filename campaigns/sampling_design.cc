#include "campaigns/sampling_design.h"

#include <bit>
#include <numeric>
#include <stdexcept>

#include "core/enum_names.h"
#include "core/random_stream.h"

namespace ridgeline::campaigns {
namespace {

/// One row of new-joe-kuo-6.21201 (Joe and Kuo 2008): degree s of the
/// primitive polynomial, its coefficients a, initial direction integers m_1..m_s.
struct JoeKuoRow {
  int s;
  std::uint32_t a;
  std::array<std::uint32_t, 7> m;
};

// Dimensions 2..32 of the table (dimension 1 is the van der Corput sequence).
constexpr std::array<JoeKuoRow, kMaxSobolDimensions - 1> kJoeKuo = {{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},
}};

using Directions = std::array<std::uint32_t, 32>;

std::array<Directions, kMaxSobolDimensions> MakeDirections() {
  std::array<Directions, kMaxSobolDimensions> all{};
  for (int k = 0; k < 32; ++k) all[0][static_cast<std::size_t>(k)] = 1U << (31 - k);
  for (std::size_t j = 1; j < all.size(); ++j) {
    const JoeKuoRow& row = kJoeKuo[j - 1];
    Directions& v = all[j];
    const auto s = static_cast<std::size_t>(row.s);
    for (std::size_t k = 0; k < s; ++k) v[k] = row.m[k] << (31 - k);
    for (std::size_t k = s; k < 32; ++k) {
      std::uint32_t value = v[k - s] ^ (v[k - s] >> s);
      for (std::size_t i = 1; i < s; ++i) {
        if (((row.a >> (s - 1 - i)) & 1U) != 0) value ^= v[k - i];
      }
      v[k] = value;
    }
  }
  return all;
}

const std::array<Directions, kMaxSobolDimensions>& SobolDirections() {
  static const std::array<Directions, kMaxSobolDimensions> kDirections = MakeDirections();
  return kDirections;
}

/// Uniform in (0, 1), never 0: (53 random bits + 1/2) 2^-53.
double OpenUniform(RandomStream& stream) { return (static_cast<double>(stream.NextU64() >> 11) + 0.5) * 0x1.0p-53; }

std::uint64_t MixBits(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint32_t SobolBits(std::uint32_t index, int dimension) {
  if (dimension < 0 || dimension >= kMaxSobolDimensions) {
    throw std::invalid_argument("Sobol dimension " + std::to_string(dimension) + " outside [0, " +
                                std::to_string(kMaxSobolDimensions) + ")");
  }
  const Directions& v = SobolDirections()[static_cast<std::size_t>(dimension)];
  std::uint32_t bits = 0;
  for (int b = 0; index != 0; ++b, index >>= 1U) {
    if ((index & 1U) != 0) bits ^= v[static_cast<std::size_t>(b)];
  }
  return bits;
}

double ScrambledSobol(std::uint64_t campaign_seed, std::uint32_t index, int dimension) {
  const std::uint32_t x = SobolBits(index, dimension);
  RandomStream stream(campaign_seed, 0, "design.sobol." + std::to_string(dimension));
  // Output digit i (bit 31 - i) = x_i XOR (random combination of the more significant digits x_0..x_{i-1}).
  std::uint32_t y = 0;
  for (int i = 0; i < 32; ++i) {
    const std::uint32_t bit = 1U << (31 - i);
    const std::uint32_t above = i == 0 ? 0U : ~((1U << (32 - i)) - 1U);
    const std::uint32_t mask = bit | (static_cast<std::uint32_t>(stream.NextU64() >> 32) & above);
    if ((std::popcount(mask & x) & 1) != 0) y |= bit;
  }
  y ^= static_cast<std::uint32_t>(stream.NextU64() >> 32);
  return (static_cast<double>(y) + 0.5) * 0x1.0p-32;
}

std::uint64_t PermuteIndex(std::uint64_t key, std::uint64_t count, std::uint64_t index) {
  if (count <= 1) return 0;
  const auto bits = static_cast<int>(std::bit_width(count - 1));
  const int half = (bits + 1) / 2;
  const std::uint64_t half_mask = (std::uint64_t{1} << half) - 1;
  std::uint64_t value = index;
  do {
    std::uint64_t left = value >> half, right = value & half_mask;
    for (std::uint64_t round = 0; round < 4; ++round) {
      const std::uint64_t next = left ^ (MixBits(key ^ (round << 56) ^ right) & half_mask);
      left = right;
      right = next;
    }
    value = (left << half) | right;
  } while (value >= count);
  return value;
}

double LatinHypercube(std::uint64_t campaign_seed, std::uint64_t count, std::uint64_t index,
                      const std::string& factor) {
  const std::string name = "design.lhs." + factor;
  const std::uint64_t stratum = PermuteIndex(StreamKey(campaign_seed, 0, name), count, index);
  RandomStream stream(campaign_seed, index, name);
  return (static_cast<double>(stratum) + OpenUniform(stream)) / static_cast<double>(count);
}

std::vector<double> SaltelliCoordinates(std::uint64_t campaign_seed, int factors, std::uint64_t flight_index) {
  const auto block = static_cast<std::uint64_t>(SaltelliBlock(factors));
  const auto row = static_cast<std::uint32_t>(flight_index / block);
  const auto matrix = static_cast<int>(flight_index % block);
  std::vector<double> u(static_cast<std::size_t>(factors));
  for (int i = 0; i < factors; ++i) {
    const bool from_b = matrix == 1 || matrix == 2 + i;
    u[static_cast<std::size_t>(i)] = ScrambledSobol(campaign_seed, row, from_b ? factors + i : i);
  }
  return u;
}

MorrisTrajectory MorrisTrajectoryOf(std::uint64_t campaign_seed, int factors, std::uint64_t trajectory) {
  RandomStream stream(campaign_seed, trajectory, "design.morris");
  MorrisTrajectory result;
  result.start_levels.resize(static_cast<std::size_t>(factors));
  for (int& level : result.start_levels) level = static_cast<int>(stream.NextU64() % kMorrisLevels);
  result.order.resize(static_cast<std::size_t>(factors));
  std::iota(result.order.begin(), result.order.end(), 0);
  for (std::size_t i = result.order.size(); i > 1; --i) {
    std::swap(result.order[i - 1], result.order[static_cast<std::size_t>(stream.NextU64() % i)]);
  }
  return result;
}

int MorrisMovedLevel(int level) {
  return level < kMorrisLevels / 2 ? level + kMorrisLevels / 2 : level - kMorrisLevels / 2;
}

std::vector<double> MorrisCoordinates(std::uint64_t campaign_seed, int factors, std::uint64_t flight_index) {
  const auto block = static_cast<std::uint64_t>(MorrisBlock(factors));
  const MorrisTrajectory trajectory = MorrisTrajectoryOf(campaign_seed, factors, flight_index / block);
  std::vector<int> levels = trajectory.start_levels;
  const auto step = static_cast<std::size_t>(flight_index % block);
  for (std::size_t s = 0; s < step; ++s) {
    int& level = levels[static_cast<std::size_t>(trajectory.order[s])];
    level = MorrisMovedLevel(level);
  }
  std::vector<double> u(levels.size());
  for (std::size_t i = 0; i < levels.size(); ++i) u[i] = (levels[i] + 0.5) / kMorrisLevels;
  return u;
}

std::vector<double> DesignCoordinates(SamplingDesign design, std::uint64_t campaign_seed, int declared_flights,
                                      const std::vector<std::string>& factors, std::uint64_t flight_index) {
  const auto d = static_cast<int>(factors.size());
  std::vector<double> u(factors.size());
  switch (design) {
    case SamplingDesign::kLhs:
      for (std::size_t i = 0; i < factors.size(); ++i) {
        u[i] = LatinHypercube(campaign_seed, static_cast<std::uint64_t>(declared_flights), flight_index, factors[i]);
      }
      return u;
    case SamplingDesign::kSobol:
      if (d > kMaxSobolDimensions) break;
      for (int i = 0; i < d; ++i) {
        u[static_cast<std::size_t>(i)] = ScrambledSobol(campaign_seed, static_cast<std::uint32_t>(flight_index), i);
      }
      return u;
    case SamplingDesign::kSaltelli:
      if (2 * d > kMaxSobolDimensions) break;
      return SaltelliCoordinates(campaign_seed, d, flight_index);
    case SamplingDesign::kMorris:
      return MorrisCoordinates(campaign_seed, d, flight_index);
    case SamplingDesign::kRandom:
      break;
  }
  throw std::invalid_argument("design " + std::string(EnumName(design)) + " cannot place " + std::to_string(d) +
                              " factors");
}

}  // namespace ridgeline::campaigns
