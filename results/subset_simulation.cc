#include "results/subset_simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/random_stream.h"

namespace ridgeline::results {
namespace {

constexpr const char* kStreamName = "rare/subset";

void Require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("subset simulation: " + what);
}

bool IsWhole(double value) { return std::abs(value - std::round(value)) < 1e-9 * std::max(1.0, std::abs(value)); }

}  // namespace

void ValidateSubsetSimulationOptions(const SubsetSimulationOptions& options) {
  Require(options.dimension >= 1 && options.dimension <= kMaxRareEventDimension,
          "dimension must be in 1.." + std::to_string(kMaxRareEventDimension));
  Require(options.level_probability > 0.0 && options.level_probability <= 0.5, "level_probability must be in (0, 0.5]");
  Require(IsWhole(1.0 / options.level_probability), "1 / level_probability must be a whole number");
  Require(options.samples_per_level >= 2 && options.samples_per_level <= kMaxRareEventBatch,
          "samples_per_level must be in 2.." + std::to_string(kMaxRareEventBatch));
  const double chains = static_cast<double>(options.samples_per_level) * options.level_probability;
  Require(IsWhole(chains) && std::round(chains) >= 1.0,
          "samples_per_level * level_probability must be a whole number >= 1");
  Require(options.max_levels >= 1, "max_levels must be >= 1");
  Require(options.budget >= options.samples_per_level, "budget must be >= samples_per_level");
  Require(options.target_cov >= 0.0 && std::isfinite(options.target_cov), "target_cov must be finite and >= 0");
  Require(options.confidence > 0.0 && options.confidence < 1.0, "confidence must be in (0, 1)");
  Require(options.initial_scale > 0.0 && options.initial_scale <= 1.0, "initial_scale must be in (0, 1]");
  Require(options.target_acceptance > 0.0 && options.target_acceptance < 1.0, "target_acceptance must be in (0, 1)");
}

SubsetSimulation::SubsetSimulation(const SubsetSimulationOptions& options) : options_(options) {
  ValidateSubsetSimulationOptions(options_);
  chain_length_ = std::lround(1.0 / options_.level_probability);
  chains_ = std::lround(static_cast<double>(options_.samples_per_level) * options_.level_probability);
  StartRun();
}

void SubsetSimulation::StartRun() {
  levels_.clear();
  level_product_ = 1.0;
  run_delta_sum_ = 0.0;
  run_evaluations_ = 0;
  chains_states_.clear();
  chain_step_ = 0;
  if (evaluations_ + options_.samples_per_level > options_.budget) {
    Stop();
    return;
  }
  DrawLevelZero();
}

void SubsetSimulation::DrawLevelZero() {
  const int d = options_.dimension;
  batch_.assign(static_cast<std::size_t>(options_.samples_per_level), RareEventSample{});
  for (RareEventSample& sample : batch_) {
    sample.index = next_index_++;
    RandomStream stream(options_.seed, static_cast<std::uint64_t>(sample.index), kStreamName);
    sample.z.resize(static_cast<std::size_t>(d));
    for (double& value : sample.z) value = stream.Normal();
  }
  margins_.assign(batch_.size(), std::numeric_limits<double>::quiet_NaN());
  told_ = 0;
}

void SubsetSimulation::DrawChainStep() {
  if (evaluations_ + chains_ > options_.budget) {
    Stop();
    return;
  }
  const int d = options_.dimension;
  batch_.assign(static_cast<std::size_t>(chains_), RareEventSample{});
  for (long c = 0; c < chains_; ++c) {
    RareEventSample& sample = batch_[static_cast<std::size_t>(c)];
    const State& current = chains_states_[static_cast<std::size_t>(c)].back();
    sample.index = next_index_++;
    RandomStream stream(options_.seed, static_cast<std::uint64_t>(sample.index), kStreamName);
    sample.z.resize(static_cast<std::size_t>(d));
    for (int k = 0; k < d; ++k) {
      const double sigma = std::min(1.0, lambda_ * sigma_hat_[static_cast<std::size_t>(k)]);
      const double rho = std::sqrt(1.0 - sigma * sigma);
      sample.z[static_cast<std::size_t>(k)] = rho * current.z[static_cast<std::size_t>(k)] + sigma * stream.Normal();
    }
  }
  margins_.assign(batch_.size(), std::numeric_limits<double>::quiet_NaN());
  told_ = 0;
}

bool SubsetSimulation::IsTold(long sample_index) const { return IsBatchSampleTold(batch_, margins_, sample_index); }

void SubsetSimulation::Tell(long sample_index, double margin) {
  const bool complete = TellBatchSample(batch_, margins_, &told_, sample_index, margin, "subset simulation");
  ++evaluations_;
  ++run_evaluations_;
  if (margin <= 0.0) ++failures_;
  if (complete) FinishBatch();
}

void SubsetSimulation::FinishBatch() {
  if (chain_step_ == 0) {
    ++stages_;
    chains_states_.assign(1, {});
    chains_states_[0].reserve(batch_.size());
    for (std::size_t i = 0; i < batch_.size(); ++i) chains_states_[0].push_back({batch_[i].z, margins_[i]});
    FinishLevel();
    return;
  }
  const double level = levels_.back();
  long accepted = 0;
  for (std::size_t c = 0; c < batch_.size(); ++c) {
    std::vector<State>& chain = chains_states_[c];
    if (margins_[c] <= level) {
      chain.push_back({batch_[c].z, margins_[c]});
      ++accepted;
    } else {
      chain.push_back(chain.back());
    }
  }
  const double acceptance = static_cast<double>(accepted) / static_cast<double>(chains_);
  lambda_ = std::exp(std::log(lambda_) +
                     (acceptance - options_.target_acceptance) / std::sqrt(static_cast<double>(chain_step_)));
  ++chain_step_;
  if (chain_step_ == chain_length_) {
    FinishLevel();
  } else {
    DrawChainStep();
  }
}

void SubsetSimulation::FinishLevel() {
  const long n = options_.samples_per_level;
  const auto nd = static_cast<double>(n);
  // Every state of the level, chain by chain, in index order.
  std::vector<const State*> states;
  states.reserve(static_cast<std::size_t>(n));
  for (const std::vector<State>& chain : chains_states_) {
    for (const State& state : chain) states.push_back(&state);
  }
  std::vector<std::size_t> order(states.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return states[a]->margin < states[b]->margin; });
  const double next = states[order[static_cast<std::size_t>(chains_ - 1)]]->margin;
  const bool last = next <= 0.0;
  const double threshold = last ? 0.0 : next;
  long below = 0;
  for (const State* state : states) below += state->margin <= threshold ? 1 : 0;
  const double p_level = last ? static_cast<double>(below) / nd : options_.level_probability;

  // Chain-correlation factor gamma_j (level 0 is independent).
  double gamma = 0.0;
  if (!levels_.empty() && p_level < 1.0) {
    const double r0 = p_level * (1.0 - p_level);
    for (long k = 1; k < chain_length_; ++k) {
      double sum = 0.0;
      for (const std::vector<State>& chain : chains_states_) {
        for (long t = 0; t + k < chain_length_; ++t) {
          const bool a = chain[static_cast<std::size_t>(t)].margin <= threshold;
          const bool b = chain[static_cast<std::size_t>(t + k)].margin <= threshold;
          sum += (a && b) ? 1.0 : 0.0;
        }
      }
      const double r_k = sum / (nd - static_cast<double>(k * chains_)) - p_level * p_level;
      gamma += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(chain_length_)) * r_k / r0;
    }
  }
  const double delta_squared = (1.0 - p_level) / (nd * p_level) * (1.0 + gamma);

  if (last) {
    runs_.push_back({level_product_ * p_level,
                     (run_delta_sum_ + std::sqrt(delta_squared)) * (run_delta_sum_ + std::sqrt(delta_squared)),
                     run_evaluations_, below});
    double largest = 0.0;
    for (const Run& run : runs_) largest = std::max(largest, static_cast<double>(run.evaluations));
    const RareEventEstimate now = Result();
    const bool more = options_.target_cov > 0.0 && now.cov > options_.target_cov &&
                      static_cast<double>(evaluations_) + largest <= static_cast<double>(options_.budget);
    if (more) {
      StartRun();
    } else {
      Stop();
    }
    return;
  }
  const bool stuck = !levels_.empty() && next >= levels_.back();
  if (stuck || static_cast<long>(levels_.size()) >= options_.max_levels) {
    Stop();
    return;
  }
  run_delta_sum_ += std::sqrt(delta_squared);
  level_product_ *= options_.level_probability;
  levels_.push_back(next);

  // Seeds: the N p0 states with the smallest margins.
  const int d = options_.dimension;
  std::vector<std::vector<State>> seeded(static_cast<std::size_t>(chains_));
  std::vector<double> mean(static_cast<std::size_t>(d), 0.0);
  for (long c = 0; c < chains_; ++c) {
    seeded[static_cast<std::size_t>(c)].reserve(static_cast<std::size_t>(chain_length_));
    seeded[static_cast<std::size_t>(c)].push_back(*states[order[static_cast<std::size_t>(c)]]);
    for (int k = 0; k < d; ++k)
      mean[static_cast<std::size_t>(k)] += seeded[static_cast<std::size_t>(c)][0].z[static_cast<std::size_t>(k)];
  }
  for (double& value : mean) value /= static_cast<double>(chains_);
  sigma_hat_.assign(static_cast<std::size_t>(d), 1.0);
  if (chains_ > 1) {
    for (int k = 0; k < d; ++k) {
      double sum = 0.0;
      for (const std::vector<State>& chain : seeded) {
        const double centred = chain[0].z[static_cast<std::size_t>(k)] - mean[static_cast<std::size_t>(k)];
        sum += centred * centred;
      }
      sigma_hat_[static_cast<std::size_t>(k)] = std::sqrt(sum / static_cast<double>(chains_ - 1));
    }
  }
  chains_states_ = std::move(seeded);
  lambda_ = options_.initial_scale;
  chain_step_ = 1;
  ++stages_;
  DrawChainStep();
}

void SubsetSimulation::Stop() {
  finished_ = true;
  batch_.clear();
  margins_.clear();
}

RareEventEstimate SubsetSimulation::Result() const {
  RareEventEstimate estimate;
  estimate.confidence = options_.confidence;
  estimate.evaluations = evaluations_;
  estimate.failures = failures_;
  estimate.stages = stages_;
  estimate.max_weight = 1.0;
  if (!runs_.empty()) {
    const auto r = static_cast<double>(runs_.size());
    double sum = 0.0;
    double variance = 0.0;
    long final_failures = 0;
    for (const Run& run : runs_) {
      sum += run.probability;
      variance += run.cov_squared * run.probability * run.probability;
      final_failures += run.final_failures;
    }
    estimate.probability = sum / r;
    estimate.cov = std::sqrt(variance) / r / estimate.probability;
    estimate.effective_sample_size = static_cast<double>(final_failures);
    const bool met = options_.target_cov == 0.0 || estimate.cov <= options_.target_cov;
    estimate.outcome = met ? RareEventOutcome::kConverged : RareEventOutcome::kBudgetExhausted;
  } else if (!levels_.empty()) {
    // The first run stopped above the failure domain: an estimate of P(g <= b_m) >= P_F.
    estimate.outcome = RareEventOutcome::kBudgetExhausted;
    estimate.probability = level_product_;
    estimate.cov = run_delta_sum_;
    estimate.unfinished_level = levels_.back();
  } else {
    estimate.outcome = RareEventOutcome::kNoFailureSeen;
    estimate.probability = 0.0;
    estimate.cov = std::numeric_limits<double>::infinity();
  }
  if (estimate.outcome != RareEventOutcome::kNoFailureSeen && estimate.probability == 0.0) {
    estimate.outcome = RareEventOutcome::kNoFailureSeen;
  }
  CompleteRareEventEstimate(&estimate);
  return estimate;
}

}  // namespace ridgeline::results
