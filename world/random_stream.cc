#include "world/random_stream.h"

#include <cmath>
#include <numbers>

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

}  // namespace

std::uint64_t HashName(std::string_view name) {
  std::uint64_t hash = 0xCBF29CE484222325ULL;
  for (const char c : name) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001B3ULL;
  }
  return hash;
}

std::uint64_t StreamKey(std::uint64_t campaign_seed, std::uint64_t flight_index,
                        std::string_view stream_name) {
  std::uint64_t key = Mix(campaign_seed ^ 0x52494447454C494EULL);  // "RIDGELIN"
  key = Mix(key ^ Mix(flight_index + 0x632BE59BD9B4E019ULL));
  key = Mix(key ^ HashName(stream_name));
  return key;
}

// cppcheck-suppress uninitMemberVar ; delegates to the constructor below, which fills state_
RandomStream::RandomStream(std::uint64_t campaign_seed, std::uint64_t flight_index,
                           std::string_view stream_name)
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

double RandomStream::Uniform() {
  return static_cast<double>(NextU64() >> 11) * 0x1.0p-53;
}

double RandomStream::Uniform(double low, double high) { return low + (high - low) * Uniform(); }

double RandomStream::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  // Box-Muller; 1 - U is in (0, 1], so the log is finite.
  const double radius = std::sqrt(-2.0 * std::log(1.0 - Uniform()));
  const double angle = 2.0 * std::numbers::pi * Uniform();
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

double RandomStream::Normal(double mean, double standard_deviation) {
  return mean + standard_deviation * Normal();
}

}  // namespace ridgeline
