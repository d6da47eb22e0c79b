// Accuracy and cost of the rare-event estimators (results/importance_sampling.h,
// results/subset_simulation.h) on limit states with exact failure
// probabilities, over many seeds per case. Prints the Markdown table of
// docs/rare-events.md: relative bias of the mean estimate, the observed CoV
// (standard deviation of the estimates over the exact value) against the
// mean estimated CoV, the coverage of the 95 % interval, the mean
// evaluations, and the variance-reduction factor against plain Monte Carlo
// at the observed CoV: (1 - p) / (p CoV_obs^2) / mean evaluations.
//
//   rare_event_benchmark [SEEDS]     (default 100 seeds per row)

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "results/importance_sampling.h"
#include "results/subset_simulation.h"
#include "test_support/rare_event_cases.h"

namespace {

using ridgeline::results::CrossEntropyImportanceSampling;
using ridgeline::results::CrossEntropyOptions;
using ridgeline::results::RareEventEstimate;
using ridgeline::results::RareEventOutcome;
using ridgeline::results::RunRareEventEstimator;
using ridgeline::results::SubsetSimulation;
using ridgeline::results::SubsetSimulationOptions;
using ridgeline::test_support::RareEventCase;

template <class Make>
void Row(const RareEventCase& limit_state, const char* method, long seeds, const Make& make) {
  double sum = 0.0;
  double sum_squared = 0.0;
  double sum_cov = 0.0;
  double sum_evaluations = 0.0;
  long covered = 0;
  long no_estimate = 0;
  for (long seed = 1; seed <= seeds; ++seed) {
    auto estimator = make(limit_state.dimension, static_cast<std::uint64_t>(seed));
    const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
    if (estimate.outcome == RareEventOutcome::kNoFailureSeen || std::isfinite(estimate.unfinished_level)) {
      ++no_estimate;
    } else {
      sum_cov += estimate.cov;
    }
    sum += estimate.probability;
    sum_squared += estimate.probability * estimate.probability;
    sum_evaluations += static_cast<double>(estimate.evaluations);
    if (estimate.lower <= limit_state.exact && limit_state.exact <= estimate.upper) ++covered;
  }
  const auto n = static_cast<double>(seeds);
  const double mean = sum / n;
  const double variance = std::max(0.0, (sum_squared - n * mean * mean) / (n - 1.0));
  const double observed_cov = std::sqrt(variance) / limit_state.exact;
  const double estimated_cov = seeds > no_estimate ? sum_cov / static_cast<double>(seeds - no_estimate) : std::nan("");
  const double evaluations = sum_evaluations / n;
  const double p = limit_state.exact;
  const double reduction =
      observed_cov > 0.0 ? (1.0 - p) / (p * observed_cov * observed_cov) / evaluations : std::nan("");
  std::printf("| %s | %s | %.3g | %+.3f | %.3f | %.3f | %.2f | %.0f | %.3g | %ld |\n", limit_state.name.c_str(), method,
              p, mean / p - 1.0, observed_cov, estimated_cov, static_cast<double>(covered) / n, evaluations, reduction,
              no_estimate);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const long seeds = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 100;
  if (seeds < 2) {
    std::fprintf(stderr, "usage: rare_event_benchmark [SEEDS >= 2]\n");
    return 64;
  }
  namespace ts = ridgeline::test_support;
  std::vector<RareEventCase> cases;
  for (const int d : {2, 5, 10, 20}) {
    for (const double p : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) cases.push_back(ts::LinearCase(d, p));
  }
  cases.push_back(ts::SphereCase(2, 1e-5));
  cases.push_back(ts::SphereCase(10, 1e-5));
  cases.push_back(ts::SphereCase(10, 1e-7));
  cases.push_back(ts::TwoSidedCase(2, 1e-5));
  cases.push_back(ts::TwoSidedCase(10, 1e-5));
  cases.push_back(ts::HalfSpacesCase(5, 3, 1e-5));
  cases.push_back(ts::HalfSpacesCase(10, 5, 1e-6));

  const auto cross_entropy = [](int d, std::uint64_t seed) {
    CrossEntropyOptions options;
    options.dimension = d;
    options.seed = seed;
    options.samples_per_stage = 1000;
    options.budget = 100'000;
    options.target_cov = 0.1;
    return CrossEntropyImportanceSampling(options);
  };
  const auto subset = [](int d, std::uint64_t seed) {
    SubsetSimulationOptions options;
    options.dimension = d;
    options.seed = seed;
    options.samples_per_level = 1000;
    options.budget = 100'000;
    return SubsetSimulation(options);
  };
  std::printf(
      "%ld seeds per row; CE-IS: N = 1000, rho = 0.1, s = 0.7, alpha = 0.1, target CoV 0.1, budget 1e5; "
      "SuS: N = 1000, p0 = 0.1, one run\n\n",
      seeds);
  std::printf(
      "| case | method | P_F | bias | CoV observed | CoV estimated | 95%% coverage | evaluations | "
      "variance reduction | no estimate |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const RareEventCase& limit_state : cases) {
    Row(limit_state, "CE-IS", seeds, cross_entropy);
    Row(limit_state, "SuS", seeds, subset);
  }
  return 0;
}
