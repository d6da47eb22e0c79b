#pragma once
/// @file
/// Ctrl-C and SIGTERM as a request to stop a campaign after the flights in
/// flight (their records kept, so `--resume` continues); a second signal
/// kills at once.

#include <atomic>

namespace ridgeline::cli {

/// Catches SIGINT and SIGTERM while alive; `flag()` turns true at the first.
class StopRequest {
 public:
  StopRequest();
  /// Restores the default handlers.
  ~StopRequest();
  StopRequest(const StopRequest&) = delete;
  StopRequest& operator=(const StopRequest&) = delete;

  /// True once a signal arrived (for RunOptions::stop and its kin).
  static const std::atomic<bool>* flag();
};

}  // namespace ridgeline::cli
