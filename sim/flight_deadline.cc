#include "sim/flight_deadline.h"

#include <string>

namespace ridgeline::sim {

FlightDeadline::FlightDeadline(const FlightOptions& options) : options_(options) {
  if (options_.wall_time_limit_s > 0.0) {
    deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                       std::chrono::duration<double>(options_.wall_time_limit_s));
  }
}

void FlightDeadline::Check() const {
  if (options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed)) {
    throw FlightStopped("flight stopped by its caller");
  }
  if (options_.wall_time_limit_s > 0.0 && std::chrono::steady_clock::now() > deadline_) {
    throw FlightDeadlineExceeded("flight exceeded its wall-time limit of " +
                                 std::to_string(options_.wall_time_limit_s) + " s");
  }
}

}  // namespace ridgeline::sim
