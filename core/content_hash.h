#pragma once
/// @file
/// The one content hash of Ridgeline: FNV-1a, 64 bit (Fowler, Noll and Vo;
/// offset basis 0xcbf29ce484222325, prime 0x100000001b3), and its one text
/// form "fnv1a64:<16 lowercase hex digits>". It names random streams
/// (core/random_stream.h), worlds (world/world_geometry.h), input files,
/// records and manifests (results/record_checksum.h). Not cryptographic: it
/// detects corruption and accidental change, not tampering.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace ridgeline {

/// Incremental FNV-1a 64 over bytes fed in order.
class Fnv1a64 {
 public:
  /// Feeds `size` bytes at `data`.
  void Bytes(const void* data, std::size_t size);
  /// Feeds the 8 bytes of `value` in memory order.
  void Double(double value) { Bytes(&value, sizeof value); }
  /// Feeds the bytes of `text`.
  void Text(std::string_view text) { Bytes(text.data(), text.size()); }
  /// The hash of everything fed so far (the offset basis when nothing was).
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xCBF29CE484222325ULL;
};

/// FNV-1a 64 of `bytes`.
std::uint64_t Fnv1a64Hash(std::string_view bytes);

/// "fnv1a64:<16 lowercase hex digits>" of `hash`.
std::string FormatContentHash(std::uint64_t hash);

}  // namespace ridgeline
