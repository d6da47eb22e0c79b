#pragma once
/// @file
/// How a flight ended, and whether that ending is evidence a statistic or a
/// gate may read. The one place that decides it: every outcome added here
/// names whether it is evidence.

#include <optional>
#include <string>
#include <string_view>

namespace ridgeline::results {

enum class FlightOutcome {
  kCompleted,            ///< Flew its mission to the end.
  kCrashed,              ///< Hit the world: the controller's failure.
  kDiverged,             ///< Its state left the physical envelope: the controller's failure.
  kInfrastructureError,  ///< Did not fly (the simulation threw or timed out): no evidence.
  kLeftWorld,            ///< Left its world's flyable region (sim/world_extent.h): no evidence past it, and
                         ///< leaving is the spec's doing, not the controller's.
};

/// The record's name of `outcome` ("completed", "crashed", ...).
const char* OutcomeName(FlightOutcome outcome);

/// The outcome named `name`, or nullopt for a name no build wrote.
std::optional<FlightOutcome> ParseFlightOutcome(std::string_view name);

/// True when a flight that ended so flew and its record is evidence about
/// the controller (it counts in rates and distributions); false when it did
/// not fly: such a flight is counted and shown, and no gate on its variant
/// can pass.
bool IsEvidence(FlightOutcome outcome);

}  // namespace ridgeline::results
