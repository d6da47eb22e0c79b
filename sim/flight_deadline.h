#pragma once
/// @file
/// A per-thread wall-clock deadline for the flight in progress, checked
/// cooperatively by the flight loop (sim/flight_simulation.cc), so a
/// runaway flight becomes an infrastructure error instead of a hang.

#include <chrono>
#include <stdexcept>

namespace ridgeline::sim {

/// Thrown by CheckFlightDeadline once the deadline has passed.
class FlightDeadlineExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sets this thread's deadline `limit_s` seconds from now for its lifetime;
/// `limit_s` <= 0 means none. Restores the previous deadline on destruction.
class ScopedFlightDeadline {
 public:
  explicit ScopedFlightDeadline(double limit_s);
  ~ScopedFlightDeadline();
  ScopedFlightDeadline(const ScopedFlightDeadline&) = delete;
  ScopedFlightDeadline& operator=(const ScopedFlightDeadline&) = delete;

 private:
  bool had_previous_;
  std::chrono::steady_clock::time_point previous_;
  double previous_limit_s_;
};

/// @throws FlightDeadlineExceeded if this thread's deadline has passed.
void CheckFlightDeadline();

}  // namespace ridgeline::sim
