#include "results/rare_event_estimate.h"

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ridgeline::results {
namespace {

double NormalQuantile(double probability) {
  return boost::math::quantile(boost::math::normal_distribution<double>(0.0, 1.0), probability);
}

/// s = sqrt(ln(1 + CoV^2)), the standard deviation of ln(estimate).
double LogSigma(double cov) { return std::sqrt(std::log1p(cov * cov)); }

bool HasEstimate(const RareEventEstimate& estimate) {
  return estimate.probability > 0.0 && std::isfinite(estimate.cov);
}

}  // namespace

const char* RareEventOutcomeName(RareEventOutcome outcome) {
  switch (outcome) {
    case RareEventOutcome::kConverged:
      return "converged";
    case RareEventOutcome::kBudgetExhausted:
      return "budget_exhausted";
    case RareEventOutcome::kNoFailureSeen:
      return "no_failure_seen";
  }
  return "unknown";
}

double RareEventBound(const RareEventEstimate& estimate, double confidence, bool upper) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("confidence must be in (0, 1)");
  if (!HasEstimate(estimate)) {
    if (!upper) return 0.0;
    if (std::isfinite(estimate.unfinished_level) && estimate.probability > 0.0 && std::isfinite(estimate.cov)) {
      return std::min(1.0, estimate.probability * std::exp(NormalQuantile(confidence) * LogSigma(estimate.cov)));
    }
    return 1.0;
  }
  const double factor = std::exp(NormalQuantile(confidence) * LogSigma(estimate.cov));
  if (std::isfinite(estimate.unfinished_level)) {
    // The estimate is of P(g <= b_m) >= P_F: an upper bound only.
    return upper ? std::min(1.0, estimate.probability * factor) : 0.0;
  }
  return upper ? std::min(1.0, estimate.probability * factor) : estimate.probability / factor;
}

void CompleteRareEventEstimate(RareEventEstimate* estimate) {
  const double one_sided = 0.5 * (1.0 + estimate->confidence);
  estimate->lower = RareEventBound(*estimate, one_sided, false);
  estimate->upper = RareEventBound(*estimate, one_sided, true);
  const double p = estimate->probability;
  const double cov = estimate->cov;
  estimate->plain_mc_evaluations = 0.0;
  estimate->variance_reduction = 0.0;
  if (p > 0.0 && p < 1.0 && cov > 0.0 && std::isfinite(cov) && !std::isfinite(estimate->unfinished_level)) {
    estimate->plain_mc_evaluations = (1.0 - p) / (p * cov * cov);
    if (estimate->evaluations > 0) {
      estimate->variance_reduction = estimate->plain_mc_evaluations / static_cast<double>(estimate->evaluations);
    }
  }
}

bool IsBatchSampleTold(std::span<const RareEventSample> batch, const std::vector<double>& margins, long sample_index) {
  if (batch.empty() || sample_index < batch.front().index || sample_index > batch.back().index) return false;
  return !std::isnan(margins[static_cast<std::size_t>(sample_index - batch.front().index)]);
}

bool TellBatchSample(std::span<const RareEventSample> batch, std::vector<double>& margins, long* told,
                     long sample_index, double margin, const char* estimator) {
  const std::string who = std::string(estimator) + ": sample " + std::to_string(sample_index);
  if (batch.empty() || sample_index < batch.front().index || sample_index > batch.back().index) {
    throw std::invalid_argument(who + " is not in the current batch");
  }
  if (std::isnan(margin)) throw std::invalid_argument(who + ": margin is NaN");
  double& slot = margins[static_cast<std::size_t>(sample_index - batch.front().index)];
  if (!std::isnan(slot)) throw std::invalid_argument(who + " was already told");
  slot = margin;
  ++*told;
  return *told == static_cast<long>(batch.size());
}

RareEventEstimate RunRareEventEstimator(RareEventEstimator& estimator,
                                        const std::function<double(std::span<const double>)>& margin) {
  while (!estimator.Finished()) {
    // Copy the untold samples first: telling the batch's last one replaces the batch.
    std::vector<RareEventSample> untold;
    for (const RareEventSample& sample : estimator.Ask()) {
      if (!estimator.IsTold(sample.index)) untold.push_back(sample);
    }
    for (const RareEventSample& sample : untold) estimator.Tell(sample.index, margin(sample.z));
  }
  return estimator.Result();
}

}  // namespace ridgeline::results
