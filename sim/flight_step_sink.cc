#include "sim/flight_step_sink.h"

#include "sim/flight.h"

namespace ridgeline::sim {

void TraceCsvSink::OnStep(const FlightModel& /*model*/, const FlightData& data) { writer_.Row(data.sample); }

void TraceCollector::OnStep(const FlightModel& /*model*/, const FlightData& data) { trace.push_back(data.sample); }

void FlightStepSinks::OnStep(const FlightModel& model, const FlightData& data) {
  for (FlightStepSink* sink : sinks_) {
    if (sink != nullptr) sink->OnStep(model, data);
  }
}

}  // namespace ridgeline::sim
