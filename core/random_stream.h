#pragma once
/// @file
/// Deterministic, independently keyed random streams.
///
/// Every random draw in Ridgeline comes from a RandomStream keyed by
/// (campaign seed, flight index, stream name). The key is a hash, so adding a
/// stream (a new sensor, a new dispersion) changes no other stream's draws,
/// and results cannot depend on thread count or completion order. The
/// generator is xoshiro256** seeded through SplitMix64; normal variates use
/// a 256-layer ziggurat (one 64-bit draw per variate ~99 % of the time; its
/// tables, wedges and tail use the math library's exp/log), so draws are
/// reproducible bit for bit on one platform and toolchain.

#include <cstdint>
#include <string_view>

namespace ridgeline {

/// Key of the stream (campaign seed, flight index, stream name).
std::uint64_t StreamKey(std::uint64_t campaign_seed, std::uint64_t flight_index, std::string_view stream_name);

/// A xoshiro256** generator owning its state; copyable, not thread-safe.
class RandomStream {
 public:
  /// Stream for (campaign seed, flight index, stream name).
  RandomStream(std::uint64_t campaign_seed, std::uint64_t flight_index, std::string_view stream_name);
  /// Stream for an already derived key (see StreamKey).
  explicit RandomStream(std::uint64_t key);

  /// Next raw 64-bit output.
  std::uint64_t NextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform in [low, high).
  double Uniform(double low, double high);
  /// Standard normal N(0, 1), by the ziggurat method (exact: rejection
  /// sampling under the density, no approximation).
  double Normal();
  /// Normal with the given mean and standard deviation.
  double Normal(double mean, double standard_deviation);

 private:
  /// The ziggurat's rare path (wedges and tail) for the draw `bits` that fell outside its layer's rectangle.
  [[gnu::noinline]] double NormalOutsideRectangles(std::uint64_t bits);
  /// A variate beyond the ziggurat's base strip edge r, signed by `negative`.
  double NormalTail(bool negative);

  std::uint64_t state_[4];
};

}  // namespace ridgeline
