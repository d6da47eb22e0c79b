#pragma once
/// @file
/// Sampling designs: how the flights of a campaign place their dispersions'
/// uniform coordinates in the unit hypercube (docs/campaign-spec.md#designs).
///
/// Every dispersion except a csv one with pick "flight" owns one coordinate
/// u in (0, 1), in path order (the design's factors). `random` draws each
/// dispersion from its own stream (campaigns/dispersion.h) and is not handled
/// here; the other designs compute u for every factor of flight k as a pure
/// function of (campaign seed, declared flight count, k), and the dispersion
/// takes its marginal's quantile at u (through the Gaussian copula for a
/// correlation group).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ridgeline::campaigns {

/// A campaign's sampling design, named in the spec by "design".
enum class SamplingDesign {
  kRandom,    ///< "random": independent draws per dispersion stream (the default).
  kLhs,       ///< "lhs": Latin hypercube over the declared flights.
  kSobol,     ///< "sobol": scrambled Sobol points, point k for flight k.
  kSaltelli,  ///< "saltelli": A, B and A_B^i rows for Sobol indices.
  kMorris,    ///< "morris": Morris trajectories for elementary effects.
};

/// Spec names of SamplingDesign (core/enum_names.h).
constexpr std::array<std::pair<SamplingDesign, std::string_view>, 5> EnumNames(SamplingDesign /*unused*/) {
  return {{{SamplingDesign::kRandom, "random"},
           {SamplingDesign::kLhs, "lhs"},
           {SamplingDesign::kSobol, "sobol"},
           {SamplingDesign::kSaltelli, "saltelli"},
           {SamplingDesign::kMorris, "morris"}}};
}

/// Dimensions of the typed-in Joe-Kuo direction-number table.
inline constexpr int kMaxSobolDimensions = 32;
/// Grid levels p of a Morris design.
inline constexpr int kMorrisLevels = 4;

/// Unscrambled Sobol point `index` in dimension `dimension` (0-based,
/// < kMaxSobolDimensions) as a 32-bit binary fraction: the XOR of the
/// direction numbers of the set bits of `index` (no Gray code), direction
/// numbers from S. Joe and F. Y. Kuo, Constructing Sobol sequences with better
/// two-dimensional projections, SIAM J. Sci. Comput. 30, 2635-2654 (2008)
/// (table new-joe-kuo-6.21201).
std::uint32_t SobolBits(std::uint32_t index, int dimension);

/// Scrambled Sobol coordinate in (0, 1): a random linear matrix scramble
/// (lower-triangular, unit diagonal) and a digital shift of SobolBits, both
/// from the stream (seed, 0, "design.sobol.<dimension>"), plus half an ulp of
/// 2^-32 so the value is never 0.
double ScrambledSobol(std::uint64_t campaign_seed, std::uint32_t index, int dimension);

/// Image of `index` in [0, count) under a keyed random bijection of [0, count)
/// (a 4-round Feistel network with cycle walking), keyed by `key`.
std::uint64_t PermuteIndex(std::uint64_t key, std::uint64_t count, std::uint64_t index);

/// Latin hypercube coordinate of flight `index` of `count` for the factor
/// named `factor`: (pi(index) + v) / count with pi = PermuteIndex keyed by the
/// stream (seed, 0, "design.lhs.<factor>") and v uniform in (0, 1) from the
/// stream (seed, index, "design.lhs.<factor>"). Each of the `count` strata of
/// width 1/count holds exactly one of flights 0..count-1.
double LatinHypercube(std::uint64_t campaign_seed, std::uint64_t count, std::uint64_t index, const std::string& factor);

/// Flights per Saltelli row: d + 2 (A, B, then A_B^1..A_B^d).
inline int SaltelliBlock(int factors) { return factors + 2; }
/// Flights per Morris trajectory: d + 1.
inline int MorrisBlock(int factors) { return factors + 1; }

/// Role of a flight in a Saltelli design: flight k is row k / (d + 2),
/// matrix k mod (d + 2): 0 = A, 1 = B, 2 + i = A_B^i (A with column i of B).
/// Row r of A is scrambled Sobol point r in dimensions 0..d-1, of B in d..2d-1.
std::vector<double> SaltelliCoordinates(std::uint64_t campaign_seed, int factors, std::uint64_t flight_index);

/// One Morris trajectory (r = flight / (d + 1)): per factor a start level
/// l in {0..p-1} and the order in which factors move, from the stream
/// (seed, r, "design.morris").
struct MorrisTrajectory {
  std::vector<int> start_levels;  ///< Level of each factor at step 0.
  std::vector<int> order;         ///< order[s - 1] = factor moved at step s.
};

/// Trajectory `trajectory` of a Morris design over `factors` factors.
MorrisTrajectory MorrisTrajectoryOf(std::uint64_t campaign_seed, int factors, std::uint64_t trajectory);

/// Level of a factor after its move: l + p/2 when l < p/2, else l - p/2 (a
/// step of +-Delta = p / (2 (p - 1)) on the grid x = l / (p - 1)).
int MorrisMovedLevel(int level);

/// Coordinates u = (l + 1/2) / p of flight `flight_index` of a Morris design:
/// step s = index mod (d + 1) of its trajectory, factors order[0..s-1] moved.
std::vector<double> MorrisCoordinates(std::uint64_t campaign_seed, int factors, std::uint64_t flight_index);

/// Uniform coordinates of every factor of flight `flight_index` under
/// `design` (not kRandom): `factors` are the factor names in path order,
/// `declared_flights` the spec's flight count.
/// @throws std::invalid_argument for kRandom or more factors than the design supports.
std::vector<double> DesignCoordinates(SamplingDesign design, std::uint64_t campaign_seed, int declared_flights,
                                      const std::vector<std::string>& factors, std::uint64_t flight_index);

}  // namespace ridgeline::campaigns
