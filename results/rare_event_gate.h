#pragma once
/// @file
/// The release gate `rate(metric) <= threshold @ confidence` decided on a
/// rare-event estimate (docs/rare-events.md#the-gate).

#include <string>
#include <vector>

#include "results/gates.h"
#include "results/rare_event_estimate.h"

namespace ridgeline::results {

/// Decides `gate` on `estimate` with the one-sided log-normal bounds at
/// c = gate.confidence (RareEventBound):
/// - PASS when the upper bound p exp(z_c s) <= threshold;
/// - FAIL when the lower bound p exp(-z_c s) > threshold;
/// - INCONCLUSIVE otherwise (and whenever no failure was seen and nothing
///   bounds the rate). flights_needed is then the total evaluations at which
///   the same estimate would decide it, from CoV^2 ~ 1/N:
///   N_needed = ceil(N CoV^2 / CoV_needed^2), CoV_needed^2 =
///   exp((ln(threshold / p) / z_c)^2) - 1; 0 (unknown) when p is 0, equal to
///   the threshold, or the run stopped above the failure domain.
/// The result's estimate is p, bound the upper bound, flights the
/// evaluations used.
/// @throws std::invalid_argument unless gate.statistic is "rate", gate.comparison
/// "<=", the threshold in (0, 1) and the confidence in (0, 1).
GateResult DecideRareRateGate(const RareEventEstimate& estimate, const GateSpec& gate);

/// What a rare-event run of one variant measured, for its gates.
struct RareEventEvidence {
  RareEventEstimate estimate;  ///< Its estimate of P(margin of `requirement` <= 0).
  std::string variant;         ///< The variant flown.
  std::string requirement;     ///< The margin estimated (results/flight_margins.h).
  bool search = false;         ///< A falsification search: it estimates no rate a gate may use.
  long not_evidence = 0;       ///< Flights that are no evidence (counted as failures in the estimate).
};

/// Decides every gate of `gates` that names `evidence.variant` (or no
/// variant) on a rare-event run:
/// - a gate `rate(M) <= t` with M = the requirement (or named like it), on
///   an estimate run: DecideRareRateGate; a PASS becomes INCONCLUSIVE when
///   any flight is no evidence (never a pass on a flight that did not fly);
/// - any other gate, and every gate of a search run: INCONCLUSIVE, with
///   the reason (the run's flights are drawn from a proposal, not the
///   nominal law, so no other statistic of them is the spec's).
std::vector<GateResult> DecideRareEventGates(const RareEventEvidence& evidence, const std::vector<GateSpec>& gates);

}  // namespace ridgeline::results
