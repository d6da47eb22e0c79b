#include "campaigns/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace ridgeline::campaigns {
namespace {

/// `path`.tmp.<pid>.<host>.<n>: unique among the processes of every host
/// that shares the directory (the shards of a rare-event run) and among the
/// threads of one process.
std::string TemporaryPath(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  static const std::string host = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) name[0] = '\0';
    return std::string(name);
  }();
  return path + ".tmp." + std::to_string(::getpid()) + "." + host + "." + std::to_string(counter.fetch_add(1));
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = TemporaryPath(path);
  const int descriptor = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor < 0) {
    throw std::runtime_error(path + ": cannot create file: " + std::strerror(errno));
  }
  const char* data = content.data();
  std::size_t remaining = content.size();
  while (remaining > 0) {
    const ssize_t written = ::write(descriptor, data, remaining);
    if (written < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(descriptor);
      ::unlink(temporary.c_str());
      throw std::runtime_error(path + ": cannot write file: " + reason);
    }
    data += written;
    remaining -= static_cast<std::size_t>(written);
  }
  if (::fsync(descriptor) != 0 || ::close(descriptor) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    throw std::runtime_error(path + ": cannot flush file: " + reason);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    throw std::runtime_error(path + ": cannot rename into place: " + reason);
  }
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)), temporary_(TemporaryPath(path_)) {
  descriptor_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (descriptor_ < 0) throw std::runtime_error(path_ + ": cannot create file: " + std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (descriptor_ >= 0) {
    ::close(descriptor_);
    ::unlink(temporary_.c_str());
  }
}

void AtomicFileWriter::Write(const std::string& text) {
  const char* data = text.data();
  std::size_t remaining = text.size();
  while (remaining > 0) {
    const ssize_t written = ::write(descriptor_, data, remaining);
    if (written < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path_ + ": cannot write file: " + std::strerror(errno));
    }
    data += written;
    remaining -= static_cast<std::size_t>(written);
  }
}

void AtomicFileWriter::Commit() {
  const int descriptor = descriptor_;
  descriptor_ = -1;
  if (::fsync(descriptor) != 0 || ::close(descriptor) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary_.c_str());
    throw std::runtime_error(path_ + ": cannot flush file: " + reason);
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary_.c_str());
    throw std::runtime_error(path_ + ": cannot rename into place: " + reason);
  }
}

}  // namespace ridgeline::campaigns
