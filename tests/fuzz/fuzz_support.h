#pragma once
// Shared by the libFuzzer harnesses: the readers under test take file paths,
// so each input is written to a private scratch directory (tmpfs when
// available) that is removed at exit.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace ridgeline::fuzz {

/// This process's scratch directory: $RIDGELINE_FUZZ_TMP, else /dev/shm, else the system temp directory.
inline const std::filesystem::path& ScratchDirectory() {
  static const std::filesystem::path directory = [] {
    std::filesystem::path base;
    if (const char* configured = std::getenv("RIDGELINE_FUZZ_TMP")) {
      base = configured;
    } else if (std::filesystem::is_directory("/dev/shm")) {
      base = "/dev/shm";
    } else {
      base = std::filesystem::temp_directory_path();
    }
    std::filesystem::path path = base / ("ridgeline_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(ScratchDirectory(), ignored);
    });
    return path;
  }();
  return directory;
}

/// Writes the fuzzer's bytes to `path` (truncating it).
inline void WriteBytes(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

/// Aborts (a crash libFuzzer reports) when an invariant of the reader does not hold.
inline void Check(bool condition) {
  if (!condition) std::abort();
}

}  // namespace ridgeline::fuzz
