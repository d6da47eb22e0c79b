#pragma once
/// @file
/// Signed per-flight margins, one per requirement (docs/metrics.md#margins):
/// positive = the flight meets the requirement, failure iff margin <= 0.
///
/// A requirement R is named by a string: a failure mode of the controller
/// ("crash", "diverged", "floor_breach") or the name of one of the spec's
/// gates (GateSpec::name, e.g. "min_clearance_m p5 >= 1"). A margin is NaN
/// (JSON null) when it cannot be computed: it is never a pass.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/flight_table.h"
#include "results/gates.h"

namespace ridgeline::results {

/// Requirement names of the failure modes that carry a margin.
inline constexpr const char* kCrashRequirement = "crash";
inline constexpr const char* kDivergedRequirement = "diverged";
inline constexpr const char* kFloorBreachRequirement = "floor_breach";

/// What a flight measured that its margins are computed from.
struct MarginInputs {
  double crash_margin_m = 0.0;     ///< Least signed 3D distance to the world [m] (sim::FlightSummary).
  double divergence_margin = 0.0;  ///< Least envelope margin [-] (sim::DivergenceMonitor::min_margin).
  double floor_clearance_m = 1.0;  ///< The spec's metrics.floor_clearance_m [m].
};

/// Margins of the flight `row` (its metrics from FlightRowFromRecord):
///   crash        = inputs.crash_margin_m [m];
///   diverged     = inputs.divergence_margin [-];
///   floor_breach = min_clearance_m - floor_clearance_m [m];
///   each gate G of `gates` whose variant is empty or row.variant, named
///   G.name (a gate named like a failure mode is left out: the failure mode
///   has that name): statistic "rate" on a failure mode with a margin: that
///   margin (NaN for another mode); otherwise, with v the flight's metric,
///   threshold - v for "<=" and v - threshold for ">=" (in the metric's unit;
///   -inf for an unsettled adjustment time, +inf).
/// A row whose outcome is no evidence gets NaN for every requirement.
std::map<std::string, double> FlightMargins(const FlightRow& row, const MarginInputs& inputs,
                                            const std::vector<GateSpec>& gates);

/// JSON of margins: a number each, null for NaN, "-inf" / "inf" for infinities.
nlohmann::json MarginsToJson(const std::map<std::string, double>& margins);

/// Reads MarginsToJson's form at JSON path `path` of `source`.
/// @throws InputError naming `source` and the path of a value that is none of those.
std::map<std::string, double> MarginsFromJson(const nlohmann::json& node, const std::string& source,
                                              const std::string& path);

}  // namespace ridgeline::results
