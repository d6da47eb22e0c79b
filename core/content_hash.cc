#include "core/content_hash.h"

#include <cstdio>

namespace ridgeline {

void Fnv1a64::Bytes(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash_ ^= bytes[i];
    hash_ *= 0x100000001B3ULL;
  }
}

std::uint64_t Fnv1a64Hash(std::string_view bytes) {
  Fnv1a64 hasher;
  hasher.Text(bytes);
  return hasher.value();
}

std::string FormatContentHash(std::uint64_t hash) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return buffer;
}

}  // namespace ridgeline
