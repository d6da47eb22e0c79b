#pragma once
/// @file
/// Subset simulation (Au & Beck 2001) of P_F = P(g(Z) <= 0), Z ~ N(0, I_d),
/// with adaptive conditional sampling (Papaioannou et al. 2015)
/// (docs/rare-events.md#subset-simulation).
///
/// Level 0 draws N points from phi. Level j sets b_{j+1} to the p0-quantile
/// of its margins (the N p0-th smallest); if b_{j+1} <= 0 the run ends with
///   P_F = p0^j (1/N) sum I(g_i <= 0),
/// else its N p0 points with g <= b_{j+1} seed N p0 Markov chains of 1/p0
/// states each (the seed is the first) whose stationary law is phi
/// conditioned on g <= b_{j+1}. Each chain step proposes, component-wise,
///   z'_k = rho_k z_k + sqrt(1 - rho_k^2) xi_k,  xi_k ~ N(0, 1),
///   sigma_k = min(1, lambda sigma_hat_k),  rho_k = sqrt(1 - sigma_k^2),
/// (sigma_hat_k the seeds' standard deviation) and accepts z' iff
/// g(z') <= b_{j+1}; after every step log lambda += (a - a*) / sqrt(step)
/// with a the step's acceptance rate and a* = target_acceptance. One chain
/// step of every chain is one batch (N p0 points).
///
/// CoV of one run, Au & Beck's bound for fully correlated levels:
/// delta = sum_j delta_j, delta_j^2 = (1 - P_j) / (N P_j) (1 + gamma_j), with
///   gamma_j = 2 sum_{k=1}^{Ns-1} (1 - k/Ns) R_j(k) / R_j(0),
///   R_j(k) = 1/(N - k Nc) sum_c sum_{t=1}^{Ns-k} I_{c,t} I_{c,t+k} - P_j^2,
/// Nc = N p0 chains of Ns = 1/p0 states, I the indicator of the next level
/// (gamma_0 = 0: level 0 is independent). Runs are repeated with fresh
/// streams while target_cov > 0 is not met and the budget allows another run
/// as large as the largest so far; R runs average to P = (1/R) sum P_r with
/// Var P = (1/R^2) sum (delta_r P_r)^2.

#include <cstdint>
#include <span>
#include <vector>

#include "results/rare_event_estimate.h"

namespace ridgeline::results {

struct SubsetSimulationOptions {
  int dimension = 0;               ///< d [-], 1..kMaxRareEventDimension.
  std::uint64_t seed = 0;          ///< Stream seed (the campaign seed).
  long samples_per_level = 1000;   ///< N [-]; N p0 and 1/p0 integers, N <= kMaxRareEventBatch.
  double level_probability = 0.1;  ///< p0 [-], in (0, 0.5].
  int max_levels = 20;             ///< Levels per run at most [-] (P_F down to about p0^max_levels), >= 1.
  long budget = 100'000;           ///< Evaluations at most [-], >= samples_per_level.
  /// Repeat runs until the combined CoV is at most this [-]; 0 = one run.
  double target_cov = 0.0;
  double confidence = 0.95;         ///< Two-sided confidence of the interval [-], (0, 1).
  double initial_scale = 0.6;       ///< lambda at the start of every level [-], (0, 1].
  double target_acceptance = 0.44;  ///< a* [-], (0, 1).
};

/// @throws std::invalid_argument naming the first option out of range.
void ValidateSubsetSimulationOptions(const SubsetSimulationOptions& options);

/// Sample index k draws from RandomStream(seed, k, "rare/subset"); indices
/// run 0, 1, ... over runs, levels and chain steps in order.
class SubsetSimulation final : public RareEventEstimator {
 public:
  /// @throws std::invalid_argument for options out of range (ValidateSubsetSimulationOptions).
  explicit SubsetSimulation(const SubsetSimulationOptions& options);

  std::span<const RareEventSample> Ask() const override { return batch_; }
  void Tell(long sample_index, double margin) override;
  bool IsTold(long sample_index) const override;
  bool Finished() const override { return finished_; }
  RareEventEstimate Result() const override;

  /// Levels b_1, b_2, ... of the current run [metric unit].
  const std::vector<double>& Levels() const { return levels_; }

 private:
  struct State {
    std::vector<double> z;
    double margin = 0.0;
  };
  struct Run {
    double probability = 0.0;
    double cov_squared = 0.0;
    long evaluations = 0;
    long final_failures = 0;
  };

  void StartRun();
  void DrawLevelZero();
  void DrawChainStep();
  void FinishBatch();
  void FinishLevel();
  void Stop();

  SubsetSimulationOptions options_;
  long chains_ = 0;        ///< Nc = N p0.
  long chain_length_ = 0;  ///< Ns = 1 / p0.
  bool finished_ = false;
  long next_index_ = 0;
  long evaluations_ = 0;
  long failures_ = 0;
  long stages_ = 0;
  std::vector<RareEventSample> batch_;
  std::vector<double> margins_;
  long told_ = 0;

  // The current run.
  long run_evaluations_ = 0;
  std::vector<double> levels_;
  double level_product_ = 1.0;                     ///< p0^j.
  double run_delta_sum_ = 0.0;                     ///< sum of delta_j so far.
  std::vector<std::vector<State>> chains_states_;  ///< [chain][state]; level 0: one chain of N.
  long chain_step_ = 0;                            ///< States filled per chain at this level.
  double lambda_ = 0.0;
  std::vector<double> sigma_hat_;
  std::vector<Run> runs_;
};

}  // namespace ridgeline::results
