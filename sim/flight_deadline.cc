#include "sim/flight_deadline.h"

#include <string>

namespace ridgeline::sim {
namespace {
thread_local bool has_deadline = false;
thread_local std::chrono::steady_clock::time_point deadline;
thread_local double deadline_limit_s = 0.0;
}  // namespace

ScopedFlightDeadline::ScopedFlightDeadline(double limit_s)
    : had_previous_(has_deadline), previous_(deadline), previous_limit_s_(deadline_limit_s) {
  has_deadline = limit_s > 0.0;
  deadline_limit_s = limit_s;
  if (has_deadline) {
    deadline = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(limit_s));
  }
}

ScopedFlightDeadline::~ScopedFlightDeadline() {
  has_deadline = had_previous_;
  deadline = previous_;
  deadline_limit_s = previous_limit_s_;
}

void CheckFlightDeadline() {
  if (has_deadline && std::chrono::steady_clock::now() > deadline) {
    throw FlightDeadlineExceeded("flight exceeded its wall-time limit of " + std::to_string(deadline_limit_s) + " s");
  }
}

}  // namespace ridgeline::sim
