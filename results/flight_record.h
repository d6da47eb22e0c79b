#pragma once
/// @file
/// One flight's record, `flights/<variant>/<index>.json` in a campaign
/// directory: its typed fields, its JSON form and where it lives. The one
/// owner of the record's keys and of the directory layout: the runner writes
/// records through it, the record store, resume, merge, replay and the
/// flight table loader read them through it.
///
/// JSON form (keys sorted, as nlohmann::json writes them):
///   {"campaign", "flight", "log_density", "margins", "parameters", "result", "seed",
///    "set", "variant", "world_hash"}
/// where "result" is the flight summary (sim/flight_summary.h) with
/// "outcome" and, for an infrastructure error, "error" and "attempts";
/// "margins" and "log_density" are written from record format
/// ridgeline-campaign-3 on (absent in older records; the crash margin graded
/// above the 3D range from format 4), "set" only for a
/// flight flown at given dispersion values.
/// The checksum that seals a record ("record_checksum", record_checksum.h)
/// is added over this JSON by the writer and is not a field.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "results/flight_outcome.h"
#include "results/flight_table.h"
#include "results/json_input.h"

namespace ridgeline::results {

/// The typed record of one flight.
struct FlightRecord {
  std::string campaign;    ///< Campaign name ("" when the record has none).
  std::string variant;     ///< Variant name.
  int flight = 0;          ///< Flight index k >= 0 (streams of (seed, k)).
  std::uint64_t seed = 0;  ///< Campaign seed.
  /// Drawn dispersion value per dotted spec path, each as drawn (number or
  /// JSON value); empty when the spec has no dispersions or the draw failed.
  nlohmann::json::object_t parameters;
  /// Content hash of the flown world; nullopt (null in JSON) when the draw failed.
  std::optional<std::string> world_hash;
  FlightOutcome outcome = FlightOutcome::kInfrastructureError;  ///< How the flight ended.
  /// Why the flight did not fly (outcome kInfrastructureError); nullopt when not recorded.
  std::optional<std::string> error;
  /// Attempts made before the infrastructure error was recorded [-]; nullopt when not recorded.
  std::optional<int> attempts;
  /// The rest of the result block: sim::FlightSummary's JSON (flown_s,
  /// crash, events, min_clearance_m, estimator, ...) without "outcome",
  /// "error" and "attempts", which are the typed fields above.
  nlohmann::json::object_t summary;
  /// Signed margin per requirement (results/flight_margins.h; NaN = none);
  /// nullopt for a record written before margins were recorded.
  std::optional<std::map<std::string, double>> margins;
  /// Natural log of the density (pmf for discrete kinds) of `parameters`
  /// under the spec's nominal dispersion law (campaigns::DispersionLogDensity)
  /// [log of 1 / the parameters' units]; nullopt when not computed (null in
  /// JSON; the key is written with `margins`).
  std::optional<double> log_density;
  /// Dispersion paths whose values were given (fly --set), not drawn, in
  /// path order; empty for a drawn flight (the key is then not written).
  std::vector<std::string> set_paths;

  /// The "result" block as written: `summary` with outcome, error and attempts.
  nlohmann::json ResultJson() const;
  /// The record's JSON (unsealed).
  nlohmann::json ToJson() const;
  /// Reason of a diverged flight (summary "divergence"; "non_finite" when a
  /// diverged record has none); "" for any other outcome.
  std::string Divergence() const;
  /// Minimum clearance [m] (summary "min_clearance_m"); nullopt when not a number.
  std::optional<double> MinClearance() const;
  /// The terrain-step events (summary "events"): an array, empty when absent.
  const nlohmann::json& Events() const;

  /// Reads a record's JSON; "record_checksum" (when present) is not read.
  /// Required: variant, flight (integer >= 0), seed (unsigned integer),
  /// result (object) with outcome (a name of flight_outcome.h). Optional:
  /// campaign (string), parameters (object), world_hash (string or null),
  /// result/error (string), result/attempts (integer >= 1).
  /// @throws InputError (flight_table.h) "<source>: <JSON path>: ..." for a
  ///         missing field, a wrong type or a value out of range.
  static FlightRecord FromJson(const nlohmann::json& record, const std::string& source);
};

/// File name of flight `flight`'s record: the index zero-padded to 6 digits
/// ("000042.json"; 7 digits from 1000000). @throws std::invalid_argument for flight < 0.
std::string RecordFileName(int flight);

/// `campaign_directory`/flights/`variant`/RecordFileName(`flight`); with an
/// empty `campaign_directory` the path relative to the campaign directory.
/// @throws std::invalid_argument for flight < 0.
std::filesystem::path RecordPath(const std::filesystem::path& campaign_directory, const std::string& variant,
                                 int flight);

/// The flight index of a record file name, or nullopt when `file_name` is
/// not one RecordFileName writes ("12.json", "abc.json", "000001.json.tmp").
std::optional<int> ParseRecordFileName(std::string_view file_name);

/// `node[key]` of a record or manifest read from `source`, where `node` is
/// the object at JSON path `path`.
/// @throws InputError "<source>: <path>/<key>: missing (expected in a flight record)".
const nlohmann::json& RequiredField(const nlohmann::json& node, const std::string& key, const std::string& source,
                                    const std::string& path);

/// `value` (at JSON path `path` of `source`) as an integer of type T.
/// nlohmann's get<T>() casts a floating-point number straight to T, undefined
/// behaviour when it is out of T's range, so only integers that fit pass.
/// @throws InputError "<source>: <path>: expected an integer in range, found ...".
template <class T>
T RequiredInteger(const nlohmann::json& value, const std::string& source, const std::string& path) {
  const bool fits = value.is_number_unsigned()  ? std::in_range<T>(value.get<std::uint64_t>())
                    : value.is_number_integer() ? std::in_range<T>(value.get<std::int64_t>())
                                                : false;
  if (!fits) throw InputError(source + ": " + path + ": expected an integer in range, found " + EchoJson(value));
  return value.get<T>();
}

}  // namespace ridgeline::results
