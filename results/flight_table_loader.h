#pragma once
/// @file
/// Loads a FlightTable from a campaign directory as campaigns/campaign_runner.cc
/// writes it (manifest.json + flights/<variant>/<index>.json); the record and
/// its file names are results/flight_record.h's.

#include <nlohmann/json.hpp>
#include <string>

#include "results/flight_record.h"
#include "results/flight_table.h"

namespace ridgeline::results {

struct FlightTableOptions {
  /// A flight breaches the floor when its minimum clearance is below this [m]
  /// (about half the paper's 1.9 m set clearance, twice the 0.48 m carton).
  double floor_clearance_m = 1.0;
  /// When false and a record has time_below_floor_s (computed in flight
  /// against the spec's metrics.floor_clearance_m), that decides instead.
  bool floor_given = false;
};

/// Row of one flight record (the JSON of flights/<variant>/<index>.json).
/// Metrics: every number (or null -> NaN) at the top of "result" (except
/// booleans), "estimator.<key>" for the estimator's counters, and the event
/// aggregates events, unsettled_events, adjustment_time_max_s,
/// adjustment_time_step_up_s / _step_down_s (first such event; +inf when
/// that event is unsettled, NaN when absent), overshoot_max_m, plus any "rise_time_s" as
/// rise_time_max_s. Failures: crash (outcome "crashed"), diverged,
/// floor_breach (time_below_floor_s > 0 when recorded and no floor given,
/// else min_clearance_m < floor), unsettled (any unsettled event). A
/// diverged or infrastructure_error flight keeps its outcome and failures
/// (counted in the rates) but every metric is NaN (left out of the
/// distributions); `divergence` holds the reason of a diverged one. A
/// left_world flight (no evidence, IsEvidence) has every metric NaN
/// and no failure.
/// @throws InputError naming `source` and the JSON path of a missing field
///         (FlightRecord::FromJson).
FlightRow FlightRowFromRecord(const nlohmann::json& record, const std::string& source,
                              const FlightTableOptions& options);
/// The row of an already read record. @throws InputError naming `source` for a malformed event.
FlightRow FlightRowFromRecord(const FlightRecord& record, const std::string& source, const FlightTableOptions& options);

/// Reads `directory`, verifying the manifest's and every record's checksum
/// (results/record_checksum.h). @throws InputError for a missing manifest,
/// an unreadable, malformed or tampered record or manifest (naming the file
/// and JSON path), a record whose flight index is not its file name, or a
/// variant without records.
FlightTable LoadFlightTable(const std::string& directory, const FlightTableOptions& options = {});

/// The gates recorded with the campaign's spec (manifest.json /spec/gates),
/// null when none. @throws InputError as LoadFlightTable.
nlohmann::json LoadCampaignGates(const std::string& directory);

/// The verified manifest.json of `directory` (its "manifest_checksum").
/// @throws InputError naming the file when missing, malformed or failing the checksum.
nlohmann::json LoadCampaignManifest(const std::string& directory);

/// Reads a JSON file. @throws InputError naming it when unreadable or malformed.
nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace ridgeline::results
