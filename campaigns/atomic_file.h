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

/// Streams a large file to a temporary next to `path`; Commit() flushes it
/// and renames it over `path`. Destroyed without Commit(), it removes the
/// temporary and `path` is untouched.
class AtomicFileWriter {
 public:
  /// @throws std::runtime_error naming `path` if the temporary cannot be created.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  /// @throws std::runtime_error on a write error.
  void Write(const std::string& text);
  /// @throws std::runtime_error on a flush or rename error.
  void Commit();

 private:
  std::string path_;
  std::string temporary_;
  int descriptor_ = -1;
};

}  // namespace ridgeline::campaigns
