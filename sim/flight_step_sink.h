#pragma once
/// @file
/// Receivers of a flight's steps as it flies (FlightOptions::step_sink): the
/// Record stage hands each one the model and the step's data, its trace
/// sample complete (Euler angles included). A long trace is streamed to its
/// file this way instead of being held in memory.

#include <vector>

#include "results/flight_trace.h"

namespace ridgeline::sim {

struct FlightModel;
struct FlightData;

/// Called once per physics step by Flight's Record stage, after the step's
/// trace sample (FlightData::sample) is complete.
class FlightStepSink {
 public:
  virtual ~FlightStepSink() = default;
  virtual void OnStep(const FlightModel& model, const FlightData& data) = 0;
};

/// Streams each step's trace sample as a CSV row (results::TraceCsvWriter).
class TraceCsvSink : public FlightStepSink {
 public:
  /// Writes the header row to `out` (which must outlive the sink).
  explicit TraceCsvSink(std::ostream& out) : writer_(out) {}
  void OnStep(const FlightModel& model, const FlightData& data) override;

 private:
  results::TraceCsvWriter writer_;
};

/// Keeps each step's trace sample in memory.
class TraceCollector : public FlightStepSink {
 public:
  void OnStep(const FlightModel& model, const FlightData& data) override;
  results::FlightTrace trace;
};

/// Hands each step to several sinks, in order (null entries are skipped).
class FlightStepSinks : public FlightStepSink {
 public:
  explicit FlightStepSinks(std::vector<FlightStepSink*> sinks) : sinks_(std::move(sinks)) {}
  void OnStep(const FlightModel& model, const FlightData& data) override;

 private:
  std::vector<FlightStepSink*> sinks_;
};

}  // namespace ridgeline::sim
