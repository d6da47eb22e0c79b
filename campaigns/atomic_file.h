#pragma once
/// @file
/// Writing files so that a crash at any moment leaves either the old content
/// or the complete new content, never a partial file.

#include <string>

namespace ridgeline::campaigns {

/// Writes `content` to `path` through a temporary file in the same directory,
/// flushed to disk and renamed over `path`.
/// @throws std::runtime_error naming `path` and the system error on failure
///         (the temporary file is removed).
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace ridgeline::campaigns
