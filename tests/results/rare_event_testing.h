#pragma once
// Drivers shared by the rare-event estimator tests: a converged estimate,
// telling batches in a shuffled order and resuming from a log of tells.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/random_stream.h"
#include "results/rare_event_estimate.h"
#include "test_support/rare_event_cases.h"

namespace ridgeline::results {

/// A converged estimate p with coefficient of variation `cov` over `evaluations`, its interval filled in.
inline RareEventEstimate ConvergedEstimate(double p, double cov, long evaluations) {
  RareEventEstimate estimate;
  estimate.outcome = RareEventOutcome::kConverged;
  estimate.probability = p;
  estimate.cov = cov;
  estimate.evaluations = evaluations;
  CompleteRareEventEstimate(&estimate);
  return estimate;
}

/// Runs `estimator` on `limit_state`, telling every batch in a shuffled
/// order (Fisher-Yates from `shuffle_seed`; 0 = reversed), and returns the
/// tells in the order they were made.
inline std::vector<std::pair<long, double>> RunShuffled(RareEventEstimator& estimator,
                                                        const test_support::RareEventCase& limit_state,
                                                        std::uint64_t shuffle_seed) {
  std::vector<std::pair<long, double>> log;
  long batch_number = 0;
  while (!estimator.Finished()) {
    std::vector<RareEventSample> batch(estimator.Ask().begin(), estimator.Ask().end());
    if (shuffle_seed == 0) {
      std::reverse(batch.begin(), batch.end());
    } else {
      RandomStream stream(shuffle_seed, static_cast<std::uint64_t>(batch_number), "test/shuffle");
      for (std::size_t i = batch.size(); i > 1; --i) {
        const auto j = static_cast<std::size_t>(stream.Uniform() * static_cast<double>(i));
        std::swap(batch[i - 1], batch[j]);
      }
    }
    for (const RareEventSample& sample : batch) {
      const double margin = limit_state.margin(sample.z);
      log.emplace_back(sample.index, margin);
      estimator.Tell(sample.index, margin);
    }
    ++batch_number;
  }
  return log;
}

/// Every field of two estimates, bit for bit.
inline void ExpectSameEstimate(const RareEventEstimate& a, const RareEventEstimate& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.probability, b.probability);
  EXPECT_EQ(a.cov, b.cov);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.failures, b.failures);
  EXPECT_EQ(a.stages, b.stages);
  EXPECT_EQ(a.effective_sample_size, b.effective_sample_size);
  EXPECT_EQ(a.max_weight, b.max_weight);
}

/// Share of `runs` seeds whose interval holds `limit_state.exact`.
template <class Make>
double Coverage(const test_support::RareEventCase& limit_state, int runs, const Make& make) {
  int covered = 0;
  for (int seed = 1; seed <= runs; ++seed) {
    auto estimator = make(static_cast<std::uint64_t>(seed));
    const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
    if (estimate.lower <= limit_state.exact && limit_state.exact <= estimate.upper) ++covered;
  }
  return static_cast<double>(covered) / runs;
}

}  // namespace ridgeline::results
