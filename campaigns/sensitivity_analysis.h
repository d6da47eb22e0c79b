#pragma once
/// @file
/// Sensitivity of every flight-table column (metric and failure indicator)
/// to the dispersions of a campaign flown with design saltelli (Sobol
/// indices) or morris (elementary effects); docs/statistics.md#sensitivity.
///
/// A flight that is no evidence (declared without a record, or an outcome
/// IsEvidence rejects) is counted per variant and listed first; a value
/// that is not finite (NaN: not computable; +inf: an unsettled event) is
/// counted per column. A column with any such flight, or a constant one,
/// gets no indices: its status says why. Nothing is dropped silently.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "results/flight_table.h"

namespace ridgeline::campaigns {

/// Indices of every variant and column of `table` (the campaign flown with
/// the resolved spec `spec_json`, manifest.json /spec) as the JSON of
/// DIR/sensitivity.json (format in docs/statistics.md#sensitivity);
/// `bootstrap` resamples for the intervals, seeded by the campaign seed.
/// @throws results::InputError when the spec's design is not saltelli or
///         morris, or a variant declares a flight count that is not a
///         whole number of the design's blocks.
nlohmann::json AnalyzeSensitivity(const results::FlightTable& table, const nlohmann::json& spec_json, int bootstrap);

/// Human-readable tables of AnalyzeSensitivity's JSON: per variant the flights
/// that are no evidence first, then per column the factors ranked by total
/// index (saltelli) or mu* (morris).
std::string SensitivityText(const nlohmann::json& analysis);

}  // namespace ridgeline::campaigns
