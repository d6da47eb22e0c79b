#pragma once
/// @file
/// Estimators of variance-based (Sobol) sensitivity indices and of Morris
/// elementary-effect statistics, with seeded percentile-bootstrap intervals
/// (docs/statistics.md#sensitivity).

#include <cstdint>
#include <vector>

namespace ridgeline::results {

/// A point estimate and its bootstrap percentile interval.
struct IndexEstimate {
  double value = 0.0;  ///< Estimate on all rows.
  double low = 0.0;    ///< Lower end of the interval (= value without bootstrap).
  double high = 0.0;   ///< Upper end of the interval (= value without bootstrap).
};

/// First-order and total Sobol indices of every factor.
struct SobolIndices {
  double variance = 0.0;                   ///< V(Y) over the A and B rows (2N values, divisor 2N - 1).
  std::vector<IndexEstimate> first_order;  ///< S_i, per factor.
  std::vector<IndexEstimate> total;        ///< S_Ti, per factor.
};

/// Sobol indices from N rows of the radial design: f_a[r] = f(A_r),
/// f_b[r] = f(B_r), f_ab[i][r] = f(A_B^i row r) (A with column i from B).
///   S_i  = (1/N) sum_r (f_B - m) (f_{A_B^i} - f_A) / V  (Saltelli et al. 2010, Comput. Phys. Commun. 181, 259)
///   S_Ti = (1/(2N)) sum_r (f_A - f_{A_B^i})^2 / V       (Jansen 1999, Comput. Phys. Commun. 117, 35)
/// with m the mean of the 2N values of A and B: centring leaves the
/// estimator's expectation unchanged (E f_{A_B^i} = E f_A) and removes the
/// m^2-sized variance it has for an output far from zero.
/// Intervals: `bootstrap` resamples of the N rows (with replacement, drawn
/// from RandomStream(seed, b, "sensitivity.bootstrap") for resample b), the
/// (1 - confidence)/2 and (1 + confidence)/2 quantiles of the resampled
/// estimates; bootstrap = 0 gives point estimates only.
/// @throws std::invalid_argument for mismatched sizes, N < 2 or V = 0 (a constant output has no indices).
SobolIndices EstimateSobolIndices(const std::vector<double>& f_a, const std::vector<double>& f_b,
                                  const std::vector<std::vector<double>>& f_ab, int bootstrap, std::uint64_t seed,
                                  double confidence = 0.95);

/// Morris statistics of one factor over r trajectories.
struct ElementaryEffectStatistics {
  double mu = 0.0;        ///< Mean of the elementary effects [output unit].
  IndexEstimate mu_star;  ///< Mean of |EE| (Campolongo et al. 2007) with its bootstrap interval.
  double sigma = 0.0;     ///< Sample standard deviation of the effects (divisor r - 1; 0 for r = 1).
};

/// Statistics per factor of `effects[i][t]` = elementary effect of factor i in
/// trajectory t; mu* intervals from `bootstrap` resamples of the trajectories
/// (stream "sensitivity.morris_bootstrap").
/// @throws std::invalid_argument for an empty or ragged `effects`.
std::vector<ElementaryEffectStatistics> MorrisStatistics(const std::vector<std::vector<double>>& effects, int bootstrap,
                                                         std::uint64_t seed, double confidence = 0.95);

}  // namespace ridgeline::results
