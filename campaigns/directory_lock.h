#pragma once
/// @file
/// One writer per output directory: an exclusive flock(2) on the lock file
/// `<directory>/.ridgeline.lock`, which holds the holder's pid. The kernel
/// drops the lock when its process ends, however it ends, so a lock file left
/// by a killed process never blocks the next writer; a holder that ends
/// normally removes the file.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace ridgeline::campaigns {

/// Name of the lock file inside a locked directory.
inline constexpr const char* kLockFileName = ".ridgeline.lock";

/// Another live process holds the directory's lock; the message names the
/// directory and that process's pid.
class DirectoryInUse : public std::runtime_error {
 public:
  DirectoryInUse(const std::string& message, long holder_pid) : std::runtime_error(message), holder_pid_(holder_pid) {}
  /// The holder's pid, or 0 if it had not written it yet.
  long holder_pid() const { return holder_pid_; }

 private:
  long holder_pid_;
};

/// The exclusive lock of one existing directory, held for the object's life.
class DirectoryLock {
 public:
  /// Takes the lock `directory`/`file_name` without waiting and writes this
  /// process's pid into the lock file. Writers that share a directory (the
  /// shards of a rare-event run) each lock their own `file_name`, which
  /// begins with kLockFileName.
  /// @throws DirectoryInUse when another process holds it.
  /// @throws std::runtime_error naming the lock file when it cannot be
  ///         created or locked (read-only directory, ...).
  explicit DirectoryLock(const std::filesystem::path& directory, const std::string& file_name = kLockFileName);
  /// Removes the lock file, then releases the lock.
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

/// Creates `directory` and its parents unless it is a directory already.
/// @throws std::runtime_error naming it when it exists as something else or
///         cannot be created.
void CreateOutputDirectory(const std::filesystem::path& directory);

/// True if `directory` holds nothing, or nothing but lock files (names
/// beginning with kLockFileName: one a killed writer left, or the caller's
/// own).
bool IsEmptyApartFromLock(const std::filesystem::path& directory);

/// True if `directory` is missing, or holds nothing but lock files and the
/// temporary of an unfinished manifest write (WriteFileAtomically's
/// "manifest.json.tmp.<pid>.<host>.<n>"): what a run killed before its
/// manifest was written leaves, or what a shard sees while another shard
/// starts the run.
bool HoldsNothingButLocksAndAManifestTemporary(const std::filesystem::path& directory);

}  // namespace ridgeline::campaigns
