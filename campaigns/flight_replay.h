#pragma once
/// @file
/// Re-flying one recorded flight of a campaign directory and comparing the
/// new record with the stored one.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/flight_step_sink.h"

namespace ridgeline::campaigns {

struct ReplayResult {
  nlohmann::json recorded;               ///< The stored record (verified).
  nlohmann::json replayed;               ///< The record of the re-flown flight (sealed).
  bool identical = false;                ///< replayed == recorded, every byte of the file text.
  std::vector<std::string> differences;  ///< JSON pointers where they differ.
  /// The manifest's record format ("format"); a record of another format
  /// than kRecordFormat (campaign_runner.h) was flown by other physics or
  /// metrics and is not expected to replay identically.
  std::string recorded_format;
};

/// Re-flies flight `flight` of `variant` from `directory`'s manifest (the
/// resolved spec: scenario, dispersions, variant overrides) with the same
/// streams, and compares. A record flown at given dispersion values (its
/// "set" paths, FlyRecordAt) flies those values again. `step_sink` (optional) receives every step as it
/// flies (sim::FlightOptions::step_sink).
/// @throws RecordError (record_store.h) if the manifest or record is missing
///         or corrupt; SpecError if the stored spec no longer parses;
///         std::invalid_argument for an unknown variant or flight.
ReplayResult ReplayFlight(const std::string& directory, const std::string& variant, int flight,
                          sim::FlightStepSink* step_sink = nullptr);

}  // namespace ridgeline::campaigns
