#include "results/rare_event_gate.h"

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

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

}  // namespace ridgeline::results
