#include "campaigns/directory_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace ridgeline::campaigns {
namespace {

/// The pid a holder wrote into the lock file `fd`, or 0. A holder writes it
/// right after taking the lock, so an empty file is read again for a while.
long ReadHolderPid(int fd) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    char text[32] = {};
    const ssize_t bytes = ::pread(fd, text, sizeof text - 1, 0);
    if (bytes > 0) {
      long pid = 0;
      for (ssize_t i = 0; i < bytes && text[i] >= '0' && text[i] <= '9'; ++i) pid = 10 * pid + (text[i] - '0');
      if (pid > 0) return pid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return 0;
}

std::string SystemError(int error) { return std::strerror(error); }

}  // namespace

DirectoryLock::DirectoryLock(const std::filesystem::path& directory, const std::string& file_name)
    : path_(directory / file_name) {
  // A holder that ends removes the file after we may have opened it: the lock
  // we then get is on a file nobody else can find, so check that the path
  // still names the locked file, and start again if not.
  for (int attempt = 0;; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path_.string() + ": cannot create: " + SystemError(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      if (error == EWOULDBLOCK) {
        const long pid = ReadHolderPid(fd_);
        ::close(fd_);
        throw DirectoryInUse(directory.string() + ": in use by another ridgeline process (pid " +
                                 (pid > 0 ? std::to_string(pid) : std::string("unknown")) + ", holding " +
                                 path_.string() + "); wait for it to end, or stop it first",
                             pid);
      }
      ::close(fd_);
      throw std::runtime_error(path_.string() + ": cannot lock: " + SystemError(error));
    }
    struct stat locked {};
    struct stat named {};
    if (::fstat(fd_, &locked) == 0 && ::stat(path_.c_str(), &named) == 0 && locked.st_dev == named.st_dev &&
        locked.st_ino == named.st_ino) {
      break;
    }
    ::close(fd_);
    if (attempt == 100) throw std::runtime_error(path_.string() + ": cannot lock: the file keeps being replaced");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno;
    ::unlink(path_.c_str());
    ::close(fd_);
    throw std::runtime_error(path_.string() + ": cannot write: " + SystemError(error));
  }
}

DirectoryLock::~DirectoryLock() {
  ::unlink(path_.c_str());
  ::close(fd_);
}

bool IsEmptyApartFromLock(const std::filesystem::path& directory) {
  std::error_code error;
  for (const std::filesystem::directory_entry& entry : std::filesystem::directory_iterator(directory, error)) {
    if (!entry.path().filename().string().starts_with(kLockFileName)) return false;
  }
  return true;
}

bool HoldsNothingButLocksAndAManifestTemporary(const std::filesystem::path& directory) {
  std::error_code error;
  if (!std::filesystem::exists(directory, error)) return true;
  for (const std::filesystem::directory_entry& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(kLockFileName)) continue;
    if (!entry.is_regular_file(error) || !name.starts_with("manifest.json.tmp.")) return false;
  }
  return !error;
}

void CreateOutputDirectory(const std::filesystem::path& directory) {
  std::error_code error;
  if (std::filesystem::exists(directory, error) && !std::filesystem::is_directory(directory, error)) {
    throw std::runtime_error(directory.string() + ": exists and is not a directory");
  }
  std::filesystem::create_directories(directory, error);
  if (error) throw std::runtime_error(directory.string() + ": cannot create: " + error.message());
}

}  // namespace ridgeline::campaigns
