#pragma once
/// @file
/// In-memory table of a campaign's flights: what every statistic, comparison,
/// gate and report reads. Independent of the file layout: a loader
/// (flight_table_loader.h) fills it from a campaign directory.

#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "results/flight_outcome.h"

namespace ridgeline::results {

/// Bad or missing campaign data (maps to exit code 65).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One flight of one variant.
struct FlightRow {
  std::string variant;                                ///< Variant name.
  long flight = 0;                                    ///< Flight index k (streams of (seed, k)).
  std::uint64_t seed = 0;                             ///< Campaign seed.
  std::map<std::string, double> parameters;           ///< Drawn dispersion values by dotted path (may be empty).
  std::string world_hash;                             ///< Hash of the flown world (empty when not recorded).
  FlightOutcome outcome = FlightOutcome::kCompleted;  ///< How the flight ended (results/flight_outcome.h).
  std::string divergence;                 ///< Reason of a "diverged" outcome (tilt, angular_rate, ...); else "".
  std::map<std::string, double> metrics;  ///< Metric name -> value; NaN when undefined for the flight.
  std::map<std::string, bool> failures;   ///< Failure mode -> occurred ("crash", "floor_breach", ...).
  /// Requirement -> signed margin (results/flight_margins.h; NaN = none); empty for a record without margins.
  std::map<std::string, double> margins;
  /// Log-density of `parameters` under the nominal law (FlightRecord::log_density); NaN when not recorded.
  double log_density = std::numeric_limits<double>::quiet_NaN();
};

/// Rows of `rows` whose outcome is no evidence (results/flight_outcome.h IsEvidence).
long MissingEvidence(const std::vector<const FlightRow*>& rows);

/// All flights of a campaign.
struct FlightTable {
  std::string campaign;    ///< Campaign name.
  std::uint64_t seed = 0;  ///< Campaign seed.
  std::string spec_json;   ///< Resolved spec, canonical JSON text (for same-spec checks).
  /// {JSON path: content hash} of every input file the manifest lists
  /// (manifest.json /inputs), canonical JSON text (for same-input checks).
  std::string inputs_json = "{}";
  std::vector<std::string> variants;  ///< Variant names in campaign order.
  std::vector<FlightRow> rows;        ///< Every flight of every variant.
  /// Flights of each variant the campaign declares for this directory (its
  /// shard's share when sharded); a variant absent here declares the rows it has.
  std::map<std::string, long> declared_flights;

  /// Rows of `variant` in flight order.
  std::vector<const FlightRow*> RowsOf(const std::string& variant) const;
  /// `metric` of every flight of `variant` in flight order (NaN where missing).
  std::vector<double> Values(const std::string& variant, const std::string& metric) const;
  /// Flights of `variant` that are no evidence: declared but without a
  /// record, or recorded with an outcome that is no evidence
  /// (results/flight_outcome.h).
  long NotFlown(const std::string& variant) const;
  /// Union of metric names over all rows, sorted.
  std::vector<std::string> MetricNames() const;
  /// Union of parameter paths over all rows, sorted.
  std::vector<std::string> ParameterNames() const;
  /// Union of failure modes over all rows, sorted.
  std::vector<std::string> FailureNames() const;
  /// Union of requirements with a margin over all rows, sorted.
  std::vector<std::string> MarginNames() const;
};

}  // namespace ridgeline::results
