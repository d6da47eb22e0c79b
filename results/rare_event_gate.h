#pragma once
/// @file
/// The release gate `rate(metric) <= threshold @ confidence` decided on a
/// rare-event estimate (docs/rare-events.md#the-gate).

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

}  // namespace ridgeline::results
