#include "core/random_stream.h"

#include <cmath>

#include "core/content_hash.h"

namespace ridgeline {
namespace {

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t Mix(std::uint64_t value) {
  std::uint64_t state = value;
  return SplitMix64(&state);
}

std::uint64_t RotateLeft(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/// Marsaglia and Tsang's 256-layer ziggurat (J. Stat. Softw. 5(8), 2000) for
/// the standard normal, with 52-bit magnitudes (as NumPy's Generator): the
/// density f(x) = exp(-x^2/2) on x >= 0 is covered by 255 rectangles and a
/// base strip (rectangle plus tail beyond r), all of area v. Layer i spans
/// [0, x_i]; x_255 = r, x_{i-1} = f^-1(v / x_i + f(x_i)).
struct ZigguratTables {
  static constexpr int kLayers = 256;
  static constexpr double kTailStart = 3.6541528853610087963519472518;  // r
  static constexpr double kLayerArea = 4.92867323399e-3;                // v
  std::int64_t accept_below[kLayers];  // ki: magnitudes below this lie under the density
  double width[kLayers];               // wi: magnitude (52-bit integer) -> x
  double density[kLayers];             // fi: f at the layer's outer edge

  ZigguratTables() {
    constexpr double kScale = 0x1.0p52;
    double edge = kTailStart;
    double previous_edge = edge;
    const double base = kLayerArea / std::exp(-0.5 * edge * edge);  // base strip width v / f(r)
    accept_below[0] = static_cast<std::int64_t>(edge / base * kScale);
    accept_below[1] = 0;
    width[0] = base / kScale;
    width[kLayers - 1] = edge / kScale;
    density[0] = 1.0;
    density[kLayers - 1] = std::exp(-0.5 * edge * edge);
    for (int i = kLayers - 2; i >= 1; --i) {
      edge = std::sqrt(-2.0 * std::log(kLayerArea / edge + std::exp(-0.5 * edge * edge)));
      accept_below[i + 1] = static_cast<std::int64_t>(edge / previous_edge * kScale);
      previous_edge = edge;
      density[i] = std::exp(-0.5 * edge * edge);
      width[i] = edge / kScale;
    }
  }
};

const ZigguratTables& Ziggurat() {
  static const ZigguratTables tables;
  return tables;
}

}  // namespace

std::uint64_t StreamKey(std::uint64_t campaign_seed, std::uint64_t flight_index, std::string_view stream_name) {
  std::uint64_t key = Mix(campaign_seed ^ 0x52494447454C494EULL);  // "RIDGELIN"
  key = Mix(key ^ Mix(flight_index + 0x632BE59BD9B4E019ULL));
  key = Mix(key ^ Fnv1a64Hash(stream_name));
  return key;
}

// cppcheck-suppress uninitMemberVar ; delegates to the constructor below, which fills state_
RandomStream::RandomStream(std::uint64_t campaign_seed, std::uint64_t flight_index, std::string_view stream_name)
    : RandomStream(StreamKey(campaign_seed, flight_index, stream_name)) {}

// cppcheck-suppress uninitMemberVar ; the loop fills all four words of state_ (cppcheck does not follow it)
RandomStream::RandomStream(std::uint64_t key) {
  std::uint64_t seeder = key;
  for (std::uint64_t& word : state_) word = SplitMix64(&seeder);
}

std::uint64_t RandomStream::NextU64() {
  const std::uint64_t result = RotateLeft(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = RotateLeft(state_[3], 45);
  return result;
}

double RandomStream::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double RandomStream::Uniform(double low, double high) { return low + (high - low) * Uniform(); }

double RandomStream::Normal() {
  // One draw: layer from the low 8 bits, sign from the next, 52-bit magnitude
  // from the rest; inside the layer's rectangle (~99.3 %) it is the variate.
  const ZigguratTables& tables = Ziggurat();
  const std::uint64_t bits = NextU64();
  const auto layer = static_cast<int>(bits & 0xFF);
  const auto magnitude = static_cast<std::int64_t>((bits >> 9) & 0x000FFFFFFFFFFFFFULL);
  if (magnitude < tables.accept_below[layer]) {
    const double x = static_cast<double>(magnitude) * tables.width[layer];
    return (bits & 0x100) != 0 ? -x : x;
  }
  return NormalOutsideRectangles(bits);
}

double RandomStream::NormalOutsideRectangles(std::uint64_t bits) {
  const ZigguratTables& tables = Ziggurat();
  for (;;) {
    const auto layer = static_cast<int>(bits & 0xFF);
    const bool negative = (bits & 0x100) != 0;
    const auto magnitude = static_cast<std::int64_t>((bits >> 9) & 0x000FFFFFFFFFFFFFULL);
    const double x = static_cast<double>(magnitude) * tables.width[layer];
    if (magnitude < tables.accept_below[layer]) return negative ? -x : x;
    if (layer == 0) return NormalTail(negative);
    // Wedge between the layer's rectangle and the density: accept under f.
    const double height = tables.density[layer] + Uniform() * (tables.density[layer - 1] - tables.density[layer]);
    if (height < std::exp(-0.5 * x * x)) return negative ? -x : x;
    bits = NextU64();
  }
}

double RandomStream::NormalTail(bool negative) {
  // Beyond r (Marsaglia 1964): x = r + e1 / r with e1, e2 exponential, accepted when 2 e2 > e1^2 / r^2.
  for (;;) {
    const double excess = -std::log1p(-Uniform()) / ZigguratTables::kTailStart;
    const double exponential = -std::log1p(-Uniform());
    if (exponential + exponential > excess * excess) {
      const double tail = ZigguratTables::kTailStart + excess;
      return negative ? -tail : tail;
    }
  }
}

double RandomStream::Normal(double mean, double standard_deviation) { return mean + standard_deviation * Normal(); }

}  // namespace ridgeline
