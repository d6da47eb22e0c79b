#pragma once
/// @file
/// The campaign report (docs/report.md): flights.csv and one self-contained
/// report.html with the charting libraries (Vega, Vega-Lite, Vega-Embed from
/// npm, results/report/package.json) inlined, so that it opens offline.

#include <nlohmann/json.hpp>
#include <string>

#include "results/campaign_statistics.h"
#include "results/flight_table.h"
#include "results/flight_trace.h"

namespace ridgeline::results {

/// The minified browser builds of the charting libraries.
struct ReportAssets {
  std::string vega;        ///< vega/build/vega.min.js
  std::string vega_lite;   ///< vega-lite/build/vega-lite.min.js
  std::string vega_embed;  ///< vega-embed/build/vega-embed.min.js
};

/// Reads the three libraries from an npm node_modules directory.
/// @throws InputError naming the missing file and how to install it.
ReportAssets LoadReportAssets(const std::string& node_modules_directory);

/// One row per flight and variant: variant, flight, seed, world_hash, outcome,
/// one "parameter:<path>" column per dispersed parameter, one column per
/// metric, one "failure:<mode>" column (0/1) per failure mode. Empty cells for
/// missing or non-finite values.
std::string FlightsCsv(const FlightTable& table);

/// Decimated trace for the report: at most `max_points` samples, each
/// {s: along-track distance [m] (horizontal path length from the first
/// sample), t, terrain, z, set (terrain + set clearance), clearance, range
/// (null when invalid), sensed (z - range, null when invalid)}.
nlohmann::json TraceForReport(const FlightTrace& trace, std::size_t max_points);

/// Everything the page draws.
nlohmann::json ReportData(const FlightTable& table, const CampaignStatistics& statistics, const nlohmann::json& gates,
                          const nlohmann::json& comparisons, const nlohmann::json& traces);

/// The report page with `data` and `assets` inlined.
/// Checks the shape the report reads of a sensitivity analysis
/// (`ridgeline sensitivity`, DIR/sensitivity.json, docs/statistics.md) and
/// returns it: design "saltelli" or "morris", factors (strings), bootstrap,
/// confidence, and per variant its name, flights, not_flown and outputs; an
/// output with status "ok" has one index per factor ({factor, first_order,
/// total} or {factor, mu_star, sigma}, intervals {value, low, high}, numbers
/// or null).
/// @throws InputError naming `source`, the JSON path and what was expected.
nlohmann::json CheckSensitivityForReport(const nlohmann::json& sensitivity, const std::string& source);

std::string BuildReportHtml(const nlohmann::json& data, const ReportAssets& assets);

}  // namespace ridgeline::results
