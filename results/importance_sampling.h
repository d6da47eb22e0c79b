#pragma once
/// @file
/// Cross-entropy adaptive importance sampling of P_F = P(g(Z) <= 0),
/// Z ~ N(0, I_d) (docs/rare-events.md#cross-entropy-importance-sampling).
///
/// Adaptive stages j = 0, 1, ... draw N points from q_j = N(mu_j, Sigma_j)
/// (q_0 = phi), set the level gamma_j = max(f, rho-quantile of the margins)
/// (f = level_floor, 0 to estimate)
/// and fit the cross-entropy update on the points with g <= gamma_j,
/// weighted by W = phi / q_j:
///   mu* = sum W z / sum W,  Sigma* = sum W (z - mu*)(z - mu*)^T / sum W,
/// smoothed: mu_{j+1} = s mu* + (1 - s) mu_j (Sigma likewise). When
/// gamma_j = f (or the stage or budget cap is hit) the final stage draws
/// batches of N from the defensive mixture q = alpha phi + (1 - alpha) q_CE
/// and estimates only from them:
///   P = (1/n) sum I(g_i <= 0) W_i,  W_i = phi(z_i) / q(z_i) <= 1 / alpha,
///   Var P ~ (1/n) [(1/n) sum I W_i^2 - P^2],  CoV = sqrt(Var P) / P.
/// It stops after the first final batch with a failure and CoV <=
/// target_cov, or when the next batch would pass the budget.

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <vector>

#include "results/rare_event_estimate.h"

namespace ridgeline::results {

/// The CE proposal's covariance.
enum class CrossEntropyCovariance {
  kFull,      ///< Fitted (d (d + 1) / 2 parameters), eigenvalues floored at min_variance.
  kIdentity,  ///< Kept at I: only the mean is fitted (mean-shift importance sampling).
};

struct CrossEntropyOptions {
  int dimension = 0;              ///< d [-], 1..kMaxRareEventDimension.
  std::uint64_t seed = 0;         ///< Stream seed (the campaign seed).
  long samples_per_stage = 1000;  ///< N [-]: points per adaptive stage and per final batch, 10..kMaxRareEventBatch.
  double rho = 0.1;               ///< Quantile of the margins that sets each level [-], (0, 0.5].
  double smoothing = 0.7;         ///< s [-]: weight of the new CE parameters, (0, 1].
  CrossEntropyCovariance covariance = CrossEntropyCovariance::kFull;  ///< What the fit adapts.
  /// Floor on every eigenvalue of the fitted covariance [-], (0, 1].
  double min_variance = 0.1;
  double defensive_weight = 0.1;  ///< alpha [-]: share of phi in the final mixture, (0, 1).
  int max_adaptive_stages = 20;   ///< Adaptive stages at most [-], >= 1.
  long budget = 100'000;          ///< Evaluations at most [-], >= samples_per_stage.
  double target_cov = 0.1;        ///< Stop at this CoV [-], >= 0 (0 = spend the budget).
  double confidence = 0.95;       ///< Two-sided confidence of the interval [-], (0, 1).
  /// f [metric unit], <= 0: the lowest level an adaptive stage sets. 0
  /// estimates P_F (adaptation stops at the failure domain); -inf keeps
  /// lowering the level toward the least margin (falsification search: the
  /// final stage then starts at the stage or budget cap).
  double level_floor = 0.0;
};

/// @throws std::invalid_argument naming the first option out of range.
void ValidateCrossEntropyOptions(const CrossEntropyOptions& options);

/// Sample index k draws from RandomStream(seed, k, "rare/ce_is"); indices run
/// 0, 1, ... over the stages in order.
class CrossEntropyImportanceSampling final : public RareEventEstimator {
 public:
  /// @throws std::invalid_argument for options out of range (ValidateCrossEntropyOptions).
  explicit CrossEntropyImportanceSampling(const CrossEntropyOptions& options);

  std::span<const RareEventSample> Ask() const override { return batch_; }
  void Tell(long sample_index, double margin) override;
  bool IsTold(long sample_index) const override;
  bool Finished() const override { return phase_ == Phase::kDone; }
  RareEventEstimate Result() const override;

  /// Mean of the current CE proposal q_CE [-], size d.
  const Eigen::VectorXd& ProposalMean() const { return mean_; }
  /// Covariance of the current CE proposal q_CE [-], d x d.
  const Eigen::MatrixXd& ProposalCovariance() const { return covariance_; }
  /// Levels gamma_j of the adaptive stages so far [metric unit].
  const std::vector<double>& Levels() const { return levels_; }

 private:
  enum class Phase { kAdaptive, kFinal, kDone };

  void DrawBatch();
  void FinishAdaptiveStage();
  void FinishFinalBatch();
  void SetProposal(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance);
  double LogProposal(const Eigen::VectorXd& z) const;

  CrossEntropyOptions options_;
  Phase phase_ = Phase::kAdaptive;
  long next_index_ = 0;
  long evaluations_ = 0;
  long failures_ = 0;
  long stages_ = 0;
  std::vector<RareEventSample> batch_;
  std::vector<double> margins_;
  long told_ = 0;

  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd cholesky_;  ///< Lower factor L of covariance_.
  double log_det_cholesky_ = 0.0;
  std::vector<double> levels_;

  long final_samples_ = 0;
  long final_failures_ = 0;
  double sum_weight_ = 0.0;          ///< sum I W over the final stage.
  double sum_weight_squared_ = 0.0;  ///< sum I W^2 over the final stage.
  double max_weight_ = 0.0;
};

}  // namespace ridgeline::results
