#include "results/rare_event_gate.h"

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ridgeline::results {
namespace {

/// Largest flights_needed reported; beyond it, 0 (unknown).
constexpr double kMaxEvaluationsNeeded = 1e15;

std::string Text(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

}  // namespace

GateResult DecideRareRateGate(const RareEventEstimate& estimate, const GateSpec& gate) {
  if (gate.statistic != "rate" || gate.comparison != "<=") {
    throw std::invalid_argument("rare-event gate '" + gate.name + "' must be a rate gate with comparison <=");
  }
  if (!(gate.threshold > 0.0 && gate.threshold < 1.0)) {
    throw std::invalid_argument("rare-event gate '" + gate.name + "' needs a threshold in (0, 1)");
  }
  if (!(gate.confidence > 0.0 && gate.confidence < 1.0)) {
    throw std::invalid_argument("rare-event gate '" + gate.name + "' needs a confidence in (0, 1)");
  }
  GateResult result;
  result.gate = gate;
  result.variant = gate.variant;
  result.estimate = estimate.probability;
  result.flights = estimate.evaluations;
  const double upper = RareEventBound(estimate, gate.confidence, true);
  const double lower = RareEventBound(estimate, gate.confidence, false);
  result.bound = upper;
  if (upper <= gate.threshold) {
    result.verdict = Verdict::kPass;
  } else if (lower > gate.threshold) {
    result.verdict = Verdict::kFail;
  } else {
    result.verdict = Verdict::kInconclusive;
    const double p = estimate.probability;
    const bool scalable = p > 0.0 && p != gate.threshold && std::isfinite(estimate.cov) && estimate.cov > 0.0 &&
                          !std::isfinite(estimate.unfinished_level);
    if (scalable) {
      const double z = boost::math::quantile(boost::math::normal_distribution<double>(0.0, 1.0), gate.confidence);
      const double s = std::log(gate.threshold / p) / z;
      const double cov_needed_squared = std::expm1(s * s);
      const double needed =
          std::ceil(static_cast<double>(estimate.evaluations) * estimate.cov * estimate.cov / cov_needed_squared);
      result.flights_needed = needed < kMaxEvaluationsNeeded ? static_cast<long>(needed) : 0;
    }
  }
  result.detail = std::string(RareEventOutcomeName(estimate.outcome)) + "; estimate " + Text(estimate.probability) +
                  ", CoV " + Text(estimate.cov) + ", one-sided " + Text(gate.confidence * 100) +
                  "% log-normal bounds [" + Text(lower) + ", " + Text(upper) + "] over " +
                  std::to_string(estimate.evaluations) + " evaluations";
  return result;
}

std::vector<GateResult> DecideRareEventGates(const RareEventEvidence& evidence, const std::vector<GateSpec>& gates) {
  std::vector<GateResult> results;
  for (const GateSpec& gate : gates) {
    if (!gate.variant.empty() && gate.variant != evidence.variant) continue;
    const bool rate_of_requirement = gate.statistic == "rate" && gate.comparison == "<=" && gate.threshold > 0.0 &&
                                     gate.threshold < 1.0 &&
                                     (gate.metric == evidence.requirement || gate.name == evidence.requirement);
    GateResult result;
    if (rate_of_requirement && !evidence.search) {
      result = DecideRareRateGate(evidence.estimate, gate);
      result.not_flown = evidence.not_evidence;
      if (result.verdict == Verdict::kPass && evidence.not_evidence > 0) {
        result.verdict = Verdict::kInconclusive;
        result.detail = std::to_string(evidence.not_evidence) +
                        " flights are no evidence (counted as failures; a gate never passes on them); " + result.detail;
      }
    } else {
      result.gate = gate;
      result.verdict = Verdict::kInconclusive;
      result.estimate = std::numeric_limits<double>::quiet_NaN();
      result.bound = std::numeric_limits<double>::quiet_NaN();
      result.flights = evidence.estimate.evaluations;
      result.not_flown = evidence.not_evidence;
      result.detail = evidence.search ? "a search run estimates no rate; decide it with `ridgeline estimate` or `run`"
                                      : "not decided by this run, an estimate of P(margin \"" + evidence.requirement +
                                            "\" <= 0); decide it with `run`";
    }
    result.variant = evidence.variant;
    results.push_back(result);
  }
  return results;
}

}  // namespace ridgeline::results
