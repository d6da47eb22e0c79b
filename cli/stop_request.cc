#include "cli/stop_request.h"

#include <csignal>

namespace ridgeline::cli {
namespace {

std::atomic<bool> stop_requested{false};

extern "C" void RequestStop(int signal_number) {
  stop_requested.store(true);
  std::signal(signal_number, SIG_DFL);  // a second signal kills at once
}

}  // namespace

StopRequest::StopRequest() {
  std::signal(SIGINT, RequestStop);
  std::signal(SIGTERM, RequestStop);
}

StopRequest::~StopRequest() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

const std::atomic<bool>* StopRequest::flag() { return &stop_requested; }

}  // namespace ridgeline::cli
