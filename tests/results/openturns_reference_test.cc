// The rare-event estimators against OpenTURNS 1.20, an independent
// implementation (docs/rare-events.md#openturns):
// the same limit states, sample sizes and level probability, M seeds each.
//
// Tolerances, from the sampling error over M independent runs:
// - Mean: |mean - exact| <= 4 SE, SE = SD / sqrt(M). By the central limit
//   theorem the mean over M runs is close to normal, so an unbiased estimator
//   leaves 4 SE once in ~16 000; subset simulation's bias is O(1/N) per level
//   (Au & Beck 2001), a few per cent at N = 1000, below 4 SE (~11 % at M = 200).
// - Spread and reported CoV of the two subset simulations: within a factor 2.
//   Both are Au & Beck's algorithm with the same N, p0 and levels; only the
//   chains differ (adaptive conditional sampling here, OpenTURNS's modified
//   Metropolis with a uniform proposal of width 2), which changes the chain
//   correlation gamma_j, not the order of the variance. The sampling error of
//   a relative SD over M = 200 runs is ~5-10 %, so the factor is the allowance
//   for the chains, not for noise.
// - Importance sampling: ridgeline's relative SD at most 2 times NAIS's, and
//   each estimator's mean reported CoV within a factor 2 of its own relative
//   SD over the seeds (an importance-sampling CoV is a sample CoV: consistent,
//   ~7 % sampling error at M = 100; a heavy-tailed weight distribution
//   under-reports by far more than 2).

#include <gtest/gtest.h>
#include <openturns/CompositeRandomVector.hxx>
#include <openturns/EvaluationImplementation.hxx>
#include <openturns/Function.hxx>
#include <openturns/LessOrEqual.hxx>
#include <openturns/Log.hxx>
#include <openturns/NAIS.hxx>
#include <openturns/NAISResult.hxx>
#include <openturns/Normal.hxx>
#include <openturns/RandomGenerator.hxx>
#include <openturns/RandomVector.hxx>
#include <openturns/SubsetSampling.hxx>
#include <openturns/ThresholdEvent.hxx>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <span>
#include <utility>
#include <vector>

#include "results/importance_sampling.h"
#include "results/subset_simulation.h"
#include "test_support/rare_event_cases.h"

namespace ridgeline::results {
namespace {

using test_support::HalfSpacesCase;
using test_support::LinearCase;
using test_support::RareEventCase;

constexpr int kDimension = 10;
constexpr double kProbability = 1e-5;
constexpr long kSamples = 1000;            // N: points per level or stage, both libraries.
constexpr double kLevelProbability = 0.1;  // p0 of subset simulation, rho of the importance sampling.
constexpr int kSubsetSeeds = 200;
constexpr int kImportanceSeeds = 100;

// The limit state's margin as an OpenTURNS function R^d -> R.
class MarginEvaluation final : public OT::EvaluationImplementation {
 public:
  explicit MarginEvaluation(RareEventCase limit_state) : limit_state_(std::move(limit_state)) {}
  MarginEvaluation* clone() const override { return new MarginEvaluation(*this); }
  OT::Point operator()(const OT::Point& z) const override {
    callsNumber_.increment();
    return OT::Point(1, limit_state_.margin(std::span<const double>(&z[0], z.getDimension())));
  }
  OT::UnsignedInteger getInputDimension() const override {
    return static_cast<OT::UnsignedInteger>(limit_state_.dimension);
  }
  OT::UnsignedInteger getOutputDimension() const override { return 1; }

 private:
  RareEventCase limit_state_;
};

// The event g(Z) <= 0, Z ~ N(0, I_d).
OT::ThresholdEvent FailureEvent(const RareEventCase& limit_state) {
  const OT::RandomVector z(OT::Normal(static_cast<OT::UnsignedInteger>(limit_state.dimension)));
  const OT::CompositeRandomVector margin(OT::Function(MarginEvaluation(limit_state)), z);
  return OT::ThresholdEvent(margin, OT::LessOrEqual(), 0.0);
}

// Per-seed results of one estimator.
struct Runs {
  std::vector<double> probability;
  std::vector<double> cov;  // The estimator's reported CoV.
  // Au & Beck's fully correlated CoV sum_j delta_j (ridgeline's reported CoV;
  // for OpenTURNS rebuilt from its per-level p_j and gamma_j).
  std::vector<double> cov_bound;
  long most_levels = 0;
};

double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (const double value : values) sum += value;
  return sum / static_cast<double>(values.size());
}

double RelativeStandardDeviation(const std::vector<double>& values) {
  const double mean = Mean(values);
  double sum = 0.0;
  for (const double value : values) sum += (value - mean) * (value - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1)) / mean;
}

// Prints the figures docs/rare-events.md quotes.
void Print(const char* estimator, const RareEventCase& limit_state, const Runs& runs) {
  std::cout << estimator << " on " << limit_state.name << ", " << runs.probability.size() << " seeds: mean / exact "
            << Mean(runs.probability) / limit_state.exact << ", relative SD "
            << RelativeStandardDeviation(runs.probability) << ", mean reported CoV " << Mean(runs.cov);
  if (!runs.cov_bound.empty()) std::cout << ", mean sum_j delta_j " << Mean(runs.cov_bound);
  std::cout << "\n";
}

// |mean - exact| <= 4 SE.
void ExpectUnbiased(const char* estimator, const RareEventCase& limit_state, const Runs& runs) {
  const double mean = Mean(runs.probability);
  const double standard_error =
      RelativeStandardDeviation(runs.probability) * mean / std::sqrt(static_cast<double>(runs.probability.size()));
  EXPECT_NEAR(mean, limit_state.exact, 4.0 * standard_error) << estimator << " on " << limit_state.name;
}

Runs RunSubsetSimulation(const RareEventCase& limit_state) {
  Runs runs;
  for (int seed = 1; seed <= kSubsetSeeds; ++seed) {
    SubsetSimulationOptions options;
    options.dimension = limit_state.dimension;
    options.seed = static_cast<std::uint64_t>(seed);
    options.samples_per_level = kSamples;
    options.level_probability = kLevelProbability;
    SubsetSimulation estimator(options);
    const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
    EXPECT_EQ(estimate.outcome, RareEventOutcome::kConverged);
    runs.probability.push_back(estimate.probability);
    runs.cov.push_back(estimate.cov);
    runs.cov_bound.push_back(estimate.cov);
    runs.most_levels = std::max(runs.most_levels, estimate.stages);
  }
  return runs;
}

// OpenTURNS's chain layout: a block of N p0 points is one step of every chain
// (a block of N would start every state of a chain from its seed).
Runs RunSubsetSampling(const RareEventCase& limit_state) {
  const OT::ThresholdEvent event = FailureEvent(limit_state);
  const auto n = static_cast<double>(kSamples);
  Runs runs;
  for (int seed = 1; seed <= kSubsetSeeds; ++seed) {
    OT::RandomGenerator::SetSeed(static_cast<OT::UnsignedInteger>(seed));
    OT::SubsetSampling algorithm(event, 2.0, kLevelProbability);
    algorithm.setMaximumOuterSampling(static_cast<OT::UnsignedInteger>(std::lround(1.0 / kLevelProbability)));
    algorithm.setBlockSize(static_cast<OT::UnsignedInteger>(std::lround(n * kLevelProbability)));
    algorithm.run();
    const OT::ProbabilitySimulationResult result = algorithm.getResult();
    runs.probability.push_back(result.getProbabilityEstimate());
    runs.cov.push_back(result.getCoefficientOfVariation());

    // delta_j^2 = (1 - p_j) / (N p_j) (1 + gamma_j) from the per-level values.
    // OpenTURNS 1.20 reports sqrt(sum_{j >= 1} delta_j^2), without level 0.
    const OT::Point cumulative = algorithm.getProbabilityEstimatePerStep();
    const OT::Point gamma = algorithm.getGammaPerStep();
    double delta_sum = 0.0;
    double reported_squared = 0.0;
    for (OT::UnsignedInteger j = 0; j < cumulative.getDimension(); ++j) {
      const double p = j == 0 ? cumulative[0] : cumulative[j] / cumulative[j - 1];
      const double delta_squared = (1.0 - p) / (n * p) * (1.0 + gamma[j]);
      delta_sum += std::sqrt(delta_squared);
      if (j > 0) reported_squared += delta_squared;
    }
    EXPECT_NEAR(std::sqrt(reported_squared), result.getCoefficientOfVariation(),
                1e-9 * result.getCoefficientOfVariation());
    runs.cov_bound.push_back(delta_sum);
    runs.most_levels = std::max(runs.most_levels, static_cast<long>(cumulative.getDimension()));
  }
  return runs;
}

void ExpectSubsetSimulationsAgree(const RareEventCase& limit_state) {
  OT::Log::Show(OT::Log::NONE);
  const Runs ridgeline = RunSubsetSimulation(limit_state);
  const Runs openturns = RunSubsetSampling(limit_state);
  Print("SubsetSimulation", limit_state, ridgeline);
  Print("OpenTURNS SubsetSampling", limit_state, openturns);
  ExpectUnbiased("SubsetSimulation", limit_state, ridgeline);
  ExpectUnbiased("OpenTURNS SubsetSampling", limit_state, openturns);

  const double spread =
      RelativeStandardDeviation(ridgeline.probability) / RelativeStandardDeviation(openturns.probability);
  EXPECT_GE(spread, 0.5);
  EXPECT_LE(spread, 2.0);

  // The same CoV formula on each library's levels and chain correlations.
  const double bound = Mean(ridgeline.cov_bound) / Mean(openturns.cov_bound);
  EXPECT_GE(bound, 0.5);
  EXPECT_LE(bound, 2.0);

  // Against OpenTURNS's own figure: by Cauchy-Schwarz, over m levels,
  // sqrt(sum_{j>=1} delta_j^2) <= sum_j delta_j <= sqrt(2 m) sqrt(sum_{j>=1} delta_j^2)
  // (delta_0 <= delta_j, gamma_0 = 0); times the factor 2 for the chains.
  const double reported = Mean(ridgeline.cov) / Mean(openturns.cov);
  const double levels = static_cast<double>(std::max(ridgeline.most_levels, openturns.most_levels));
  EXPECT_GE(reported, 0.5);
  EXPECT_LE(reported, 2.0 * std::sqrt(2.0 * levels));
}

TEST(OpenTurnsReference, SubsetSimulationAgreesWithSubsetSamplingOnALinearLimitState) {
  ExpectSubsetSimulationsAgree(LinearCase(kDimension, kProbability));
}

TEST(OpenTurnsReference, SubsetSimulationAgreesWithSubsetSamplingOnASeriesSystem) {
  ExpectSubsetSimulationsAgree(HalfSpacesCase(kDimension, 3, kProbability));
}

// Ridgeline's mean-shift family (covariance kIdentity): the optimal Gaussian
// proposal's shape for a linear limit state is I but for one direction.
TEST(OpenTurnsReference, CrossEntropyImportanceSamplingAgreesWithNaisOnALinearLimitState) {
  OT::Log::Show(OT::Log::NONE);
  const RareEventCase limit_state = LinearCase(kDimension, kProbability);
  Runs ridgeline;
  for (int seed = 1; seed <= kImportanceSeeds; ++seed) {
    CrossEntropyOptions options;
    options.dimension = limit_state.dimension;
    options.seed = static_cast<std::uint64_t>(seed);
    options.samples_per_stage = kSamples;
    options.rho = kLevelProbability;
    options.covariance = CrossEntropyCovariance::kIdentity;
    options.target_cov = 1.0;  // one final batch of N
    CrossEntropyImportanceSampling estimator(options);
    const RareEventEstimate estimate = RunRareEventEstimator(estimator, limit_state.margin);
    EXPECT_EQ(estimate.outcome, RareEventOutcome::kConverged);
    ridgeline.probability.push_back(estimate.probability);
    ridgeline.cov.push_back(estimate.cov);
  }
  Runs openturns;
  const OT::ThresholdEvent event = FailureEvent(limit_state);
  for (int seed = 1; seed <= kImportanceSeeds; ++seed) {
    OT::RandomGenerator::SetSeed(static_cast<OT::UnsignedInteger>(seed));
    OT::NAIS algorithm(event, kLevelProbability);
    algorithm.setMaximumOuterSampling(1);
    algorithm.setBlockSize(kSamples);
    algorithm.run();
    const OT::NAISResult result = algorithm.getResult();
    openturns.probability.push_back(result.getProbabilityEstimate());
    openturns.cov.push_back(result.getCoefficientOfVariation());
  }
  Print("CrossEntropyImportanceSampling", limit_state, ridgeline);
  Print("OpenTURNS NAIS", limit_state, openturns);
  ExpectUnbiased("CrossEntropyImportanceSampling", limit_state, ridgeline);
  ExpectUnbiased("OpenTURNS NAIS", limit_state, openturns);

  const double ridgeline_spread = RelativeStandardDeviation(ridgeline.probability);
  const double openturns_spread = RelativeStandardDeviation(openturns.probability);
  EXPECT_LE(ridgeline_spread, 2.0 * openturns_spread);
  const auto expect_calibrated = [](const char* estimator, const Runs& runs, double spread) {
    const double calibration = Mean(runs.cov) / spread;
    EXPECT_GE(calibration, 0.5) << estimator;
    EXPECT_LE(calibration, 2.0) << estimator;
  };
  expect_calibrated("CrossEntropyImportanceSampling", ridgeline, ridgeline_spread);
  expect_calibrated("OpenTURNS NAIS", openturns, openturns_spread);
}

}  // namespace
}  // namespace ridgeline::results
