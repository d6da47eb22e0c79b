#pragma once
/// @file
/// CMA-ES (Hansen 2016, "The CMA Evolution Strategy: A Tutorial", the
/// (mu/mu_w, lambda) strategy with rank-one and rank-mu updates) minimising
/// the margin g(z) over standard normal space, as an ask/tell search for
/// `ridgeline search --method cma-es` (docs/rare-events.md#on-flights).
///
/// Generation j draws lambda points x_k = m + sigma B D n_k, n_k ~ N(0, I),
/// (C = B D^2 B^T), ranks them by margin (ties by sample index), and updates
///   m' = sum_{i<=mu} w_i x_{i:lambda},
///   p_s' = (1 - c_s) p_s + sqrt(c_s (2 - c_s) mu_eff) C^{-1/2} (m' - m) / sigma,
///   p_c' = (1 - c_c) p_c + h_s sqrt(c_c (2 - c_c) mu_eff) (m' - m) / sigma,
///   C' = (1 - c_1 - c_mu) C + c_1 (p_c p_c^T + (1 - h_s) c_c (2 - c_c) C)
///        + c_mu sum w_i y_i y_i^T,  y_i = (x_{i:lambda} - m) / sigma,
///   sigma' = sigma exp((c_s / d_s) (|p_s| / E|N(0, I)| - 1)),
/// with the tutorial's default constants. It starts at the nominal (m = 0,
/// sigma = 1, C = I) and runs whole generations until the next would pass the
/// budget. It estimates no probability: Result() carries the evaluations and
/// failures only (outcome kBudgetExhausted, probability 0, CoV +inf).

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <vector>

#include "results/rare_event_estimate.h"

namespace ridgeline::results {

struct CmaEsOptions {
  int dimension = 0;       ///< d [-], 1..kMaxRareEventDimension.
  std::uint64_t seed = 0;  ///< Stream seed (the campaign seed).
  /// lambda [-]: points per generation, 2..kMaxRareEventBatch; 0 = 4 + floor(3 ln d).
  long population = 0;
  long budget = 10'000;       ///< Evaluations at most [-], >= one generation.
  double initial_step = 1.0;  ///< sigma at the start [-], > 0.
};

/// The default lambda for dimension d: 4 + floor(3 ln d).
long CmaEsDefaultPopulation(int dimension);

/// @throws std::invalid_argument naming the first option out of range.
void ValidateCmaEsOptions(const CmaEsOptions& options);

/// Sample index k draws from RandomStream(seed, k, "rare/cma_es"); indices run
/// 0, 1, ... over the generations in order.
class CmaEsSearch final : public RareEventEstimator {
 public:
  /// @throws std::invalid_argument for options out of range (ValidateCmaEsOptions).
  explicit CmaEsSearch(const CmaEsOptions& options);

  std::span<const RareEventSample> Ask() const override { return batch_; }
  void Tell(long sample_index, double margin) override;
  bool IsTold(long sample_index) const override;
  bool Finished() const override { return batch_.empty(); }
  RareEventEstimate Result() const override;

  const Eigen::VectorXd& Mean() const { return mean_; }  ///< m [-].
  double StepSize() const { return sigma_; }             ///< sigma [-].
  long Generations() const { return generations_; }      ///< Generations completed.

 private:
  void DrawGeneration();
  void Update();

  CmaEsOptions options_;
  long lambda_ = 0;
  long mu_ = 0;
  std::vector<double> weights_;
  double mu_eff_ = 0.0;
  double c_c_ = 0.0;
  double c_s_ = 0.0;
  double c_1_ = 0.0;
  double c_mu_ = 0.0;
  double d_s_ = 0.0;
  double chi_n_ = 0.0;

  Eigen::VectorXd mean_;
  double sigma_ = 1.0;
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd basis_;   ///< B: eigenvectors of C.
  Eigen::VectorXd scales_;  ///< D: square roots of C's eigenvalues.
  Eigen::VectorXd path_c_;
  Eigen::VectorXd path_s_;

  std::vector<RareEventSample> batch_;
  std::vector<double> margins_;
  long told_ = 0;
  long next_index_ = 0;
  long evaluations_ = 0;
  long failures_ = 0;
  long generations_ = 0;
};

}  // namespace ridgeline::results
