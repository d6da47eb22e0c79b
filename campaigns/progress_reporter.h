#pragma once
/// @file
/// Progress of a campaign run on stderr: a redrawn bar on a terminal
/// (done/total, flights per second, ETA, failures), a plain line every
/// `line_interval_s` otherwise (logs, CI). Runs its own thread; counters are
/// atomics the workers bump.

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

namespace ridgeline::campaigns {

class ProgressReporter {
 public:
  /// Starts reporting `total` flights of which `already_done` exist (resume).
  /// With `enabled` false it only counts.
  ProgressReporter(long total, long already_done, bool enabled, double line_interval_s = 10.0);
  ~ProgressReporter();  ///< Stops the thread and prints the final state.
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// One flight stored; `failure` counts crashes, divergences and infrastructure errors.
  void FlightDone(bool failure);
  /// Stops the thread and prints the final state (idempotent).
  void Finish();

 private:
  void Loop();
  void Print(bool final_line);

  const long total_;
  const long already_done_;
  const bool enabled_;
  const bool terminal_;
  const double line_interval_s_;
  std::atomic<long> done_{0};
  std::atomic<long> failures_{0};
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace ridgeline::campaigns
