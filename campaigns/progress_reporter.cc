#include "campaigns/progress_reporter.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <string>

namespace ridgeline::campaigns {
namespace {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long total = std::lround(seconds);
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", total / 3600, (total / 60) % 60, total % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld", total / 60, total % 60);
  }
  return buffer;
}

}  // namespace

ProgressReporter::ProgressReporter(long total, long already_done, bool enabled, double line_interval_s)
    : total_(total),
      already_done_(already_done),
      enabled_(enabled),
      terminal_(enabled && ::isatty(STDERR_FILENO) != 0),
      line_interval_s_(line_interval_s),
      start_(std::chrono::steady_clock::now()) {
  if (enabled_) thread_ = std::thread([this] { Loop(); });
}

ProgressReporter::~ProgressReporter() { Finish(); }

void ProgressReporter::FlightDone(bool failure) {
  done_.fetch_add(1, std::memory_order_relaxed);
  if (failure) failures_.fetch_add(1, std::memory_order_relaxed);
}

void ProgressReporter::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (enabled_) Print(true);
}

void ProgressReporter::Loop() {
  const auto interval = std::chrono::duration<double>(terminal_ ? 0.25 : line_interval_s_);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, interval, [this] { return stopping_; })) {
    lock.unlock();
    Print(false);
    lock.lock();
  }
}

void ProgressReporter::Print(bool final_line) {
  const long done = done_.load(std::memory_order_relaxed);
  const long stored = already_done_ + done;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total_ - stored) / rate : std::nan("");
  const long failures = failures_.load(std::memory_order_relaxed);
  char line[256];
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? static_cast<int>(kWidth * stored / total_) : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, ' ');
    std::snprintf(line, sizeof(line), "\r[%s] %ld/%ld  %.1f flights/s  ETA %s  failures %ld ", bar.c_str(), stored,
                  total_, rate, FormatDuration(eta).c_str(), failures);
    std::fputs(line, stderr);
    if (final_line) std::fputs("\n", stderr);
  } else {
    std::snprintf(line, sizeof(line), "progress: %ld/%ld flights, %.1f flights/s, ETA %s, failures %ld\n", stored,
                  total_, rate, FormatDuration(eta).c_str(), failures);
    std::fputs(line, stderr);
  }
  std::fflush(stderr);
}

}  // namespace ridgeline::campaigns
