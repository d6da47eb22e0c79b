#pragma once
/// @file
/// Release gates on campaign statistics (format in docs/statistics.md#gates).
/// A verdict uses the one-sided confidence bound, never the point estimate
/// alone: PASS when the bound meets the requirement; FAIL when the bound and
/// the point estimate both miss it; INCONCLUSIVE when the bound misses but the
/// point estimate meets it, with the flights that would decide it if the
/// observed behaviour held.

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/flight_table.h"

namespace ridgeline::results {

struct GateSpec {
  std::string name;          ///< Label; defaults to "<metric> <statistic> <comparison> <threshold>".
  std::string variant;       ///< Variant to gate; empty = every variant (one result each).
  std::string metric;        ///< Metric name, or a failure mode for statistic "rate".
  std::string statistic;     ///< "mean", "pNN[.N]" (a quantile, e.g. "p95", "p99.73") or "rate".
  std::string comparison;    ///< "<=" or ">=": the requirement is statistic <comparison> threshold.
  double threshold = 0.0;    ///< In the metric's unit (a probability for "rate").
  double confidence = 0.95;  ///< Of the one-sided bound, in (0, 1).
  /// `rate` only: the good end p0 of the sequential test's indifference region
  /// (a probability; NaN = threshold / 2 for "<=", (1 + threshold) / 2 for ">=").
  double indifference = std::numeric_limits<double>::quiet_NaN();
  std::string source_path;  ///< JSON pointer of the gate in its file (for messages).
};

/// Parses `document`: either {"gates": [...]} or a bare array of gate objects.
/// @throws InputError naming `source` and the JSON path of every problem.
std::vector<GateSpec> ParseGates(const nlohmann::json& document, const std::string& source);

enum class Verdict { kPass, kFail, kInconclusive };
const char* VerdictName(Verdict verdict);

struct GateResult {
  GateSpec gate;
  std::string variant;  ///< The variant this result is about.
  Verdict verdict = Verdict::kInconclusive;
  double estimate = 0.0;    ///< Point estimate of the statistic (NaN if none).
  double bound = 0.0;       ///< One-sided bound at gate.confidence (+-inf when the data cannot bound it).
  long flights = 0;         ///< Flights used (finite values).
  long flights_needed = 0;  ///< For INCONCLUSIVE: flights that would decide it; else 0.
  long not_flown = 0;       ///< Declared flights of the variant that are no evidence (FlightTable::NotFlown).
  long left_world = 0;      ///< Of not_flown, the flights that left their world (outcome left_world).
  std::string detail;       ///< One-line explanation.
};

/// Evaluates every gate on every variant it names, on the flights that are
/// evidence only (results/flight_outcome.h). A gate whose variant has
/// declared flights that are no evidence (not flown, errored or missing) is
/// never PASS: such a pass becomes INCONCLUSIVE, with every declared flight
/// needed; a FAIL on the flown flights stays FAIL. Bootstrap bounds (mean)
/// derive their stream from the table's seed and the gate's name.
/// @throws InputError for an unknown variant, metric or failure mode.
std::vector<GateResult> EvaluateGates(const FlightTable& table, const std::vector<GateSpec>& gates);

/// 0 all pass, 1 any fails, 2 none fails but some inconclusive.
int GateExitCode(const std::vector<GateResult>& results);
/// Plain-text table for stdout.
std::string GatesTable(const std::vector<GateResult>& results);
std::string GatesJUnitXml(const std::vector<GateResult>& results, const std::string& suite_name);
std::string GatesMarkdown(const std::vector<GateResult>& results);
nlohmann::json ToJson(const std::vector<GateResult>& results);

}  // namespace ridgeline::results
