#include "results/flight_outcome.h"

#include <array>
#include <utility>

namespace ridgeline::results {
namespace {

constexpr std::array<std::pair<FlightOutcome, const char*>, 5> kNames = {{
    {FlightOutcome::kCompleted, "completed"},
    {FlightOutcome::kCrashed, "crashed"},
    {FlightOutcome::kDiverged, "diverged"},
    {FlightOutcome::kInfrastructureError, "infrastructure_error"},
    {FlightOutcome::kLeftWorld, "left_world"},
}};

}  // namespace

const char* OutcomeName(FlightOutcome outcome) {
  for (const auto& [value, name] : kNames) {
    if (value == outcome) return name;
  }
  return "?";
}

std::optional<FlightOutcome> ParseFlightOutcome(std::string_view name) {
  for (const auto& [value, known] : kNames) {
    if (name == known) return value;
  }
  return std::nullopt;
}

bool IsEvidence(FlightOutcome outcome) {
  switch (outcome) {
    case FlightOutcome::kCompleted:
    case FlightOutcome::kCrashed:
    case FlightOutcome::kDiverged:
      return true;
    case FlightOutcome::kInfrastructureError:
    case FlightOutcome::kLeftWorld:
      return false;
  }
  return false;
}

}  // namespace ridgeline::results
