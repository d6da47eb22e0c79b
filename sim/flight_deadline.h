#pragma once
/// @file
/// The limits a caller puts on one flight from outside the simulation: a
/// wall-clock deadline and a stop token, checked cooperatively by the flight
/// (sim/flight.h) every kCheckEverySteps physics steps, so a runaway flight
/// becomes an infrastructure error instead of a hang and a campaign can stop
/// the flights in progress.

#include <atomic>
#include <chrono>
#include <stdexcept>

namespace ridgeline::sim {

class FlightStepSink;

/// Thrown by FlightDeadline::Check once the wall-time limit has passed.
class FlightDeadlineExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown by FlightDeadline::Check once the stop token is set.
class FlightStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a caller limits a flight by, and where it streams the flight's steps.
struct FlightOptions {
  /// Wall-clock time the flight may take from its construction [s]; <= 0: no limit.
  double wall_time_limit_s = 0.0;
  /// When not null and set, the flight stops at its next check (FlightStopped).
  /// Must outlive the flight.
  const std::atomic<bool>* stop = nullptr;
  /// When not null, receives every step as it is recorded (sim/flight_step_sink.h),
  /// the trace sample complete. Must outlive the flight.
  FlightStepSink* step_sink = nullptr;
};

/// The wall-time limit and stop token of one flight, started at construction.
class FlightDeadline {
 public:
  /// Physics steps between two checks (a check reads the steady clock).
  static constexpr long kCheckEverySteps = 1024;

  explicit FlightDeadline(const FlightOptions& options);

  /// @throws FlightDeadlineExceeded if the wall-time limit has passed.
  /// @throws FlightStopped if the stop token is set.
  void Check() const;

 private:
  FlightOptions options_;
  std::chrono::steady_clock::time_point deadline_;
};

}  // namespace ridgeline::sim
