#pragma once
/// @file
/// Shared types of the rare-event estimators (docs/rare-events.md): the
/// ask/tell interface, the sample a flight is flown at, and the estimate.
///
/// A point is z in R^d, standard normal space; the limit state is the signed
/// margin g(z) (positive = pass); failure iff g(z) <= 0, and the estimators
/// estimate P_F = P(g(Z) <= 0) for Z ~ N(0, I_d).

#include <functional>
#include <limits>
#include <span>
#include <vector>

namespace ridgeline::results {

/// Largest dimension d the estimators accept (state and heap stay bounded).
inline constexpr int kMaxRareEventDimension = 64;
/// Largest batch (samples per stage or level) the estimators accept.
inline constexpr long kMaxRareEventBatch = 1'000'000;

/// One point an estimator asks to be evaluated.
struct RareEventSample {
  long index = 0;         ///< Stable sample index (unique over the whole run; a flight index).
  std::vector<double> z;  ///< The point in standard normal space [-], size d.
  /// log phi(z) - log q(z) of the density q it was drawn from [-]; 0 for
  /// subset simulation (its points are not weighted).
  double log_likelihood_ratio = 0.0;
};

/// How an estimation ended.
enum class RareEventOutcome {
  kConverged,        ///< Finished, with CoV <= target_cov.
  kBudgetExhausted,  ///< Stopped at the evaluation budget (CoV above target, or the run unfinished).
  kNoFailureSeen,    ///< Finished or stopped without one failure in the sample the estimate uses.
};
const char* RareEventOutcomeName(RareEventOutcome outcome);

/// Result of a rare-event estimation. The interval is log-normal on the
/// estimate: with s = sqrt(ln(1 + CoV^2)) and z_c the standard normal
/// quantile at (1 + confidence) / 2, [p exp(-z_c s), p exp(z_c s)].
/// One-sided bounds (RareEventBound) use the quantile at the confidence.
struct RareEventEstimate {
  RareEventOutcome outcome = RareEventOutcome::kNoFailureSeen;
  double probability = 0.0;  ///< Estimate of P_F [-]; 0 when no failure was seen.
  /// Estimated coefficient of variation of `probability` [-]; +inf when no
  /// failure was seen.
  double cov = 0.0;
  double confidence = 0.95;  ///< Two-sided confidence of [lower, upper] [-].
  double lower = 0.0;        ///< Lower end of the interval [-].
  /// Upper end of the interval [-]; 1 when nothing bounds P_F from above.
  double upper = 1.0;
  long evaluations = 0;  ///< Margins told (every evaluation the run used).
  long failures = 0;     ///< Margins <= 0 seen over the whole run.
  long stages = 0;       ///< CE stages (adaptive + final batches) or subset levels over all runs.
  /// Kish effective sample size of the final-stage failure weights [-]
  /// (importance sampling; the count of final-level failures for subset simulation).
  double effective_sample_size = 0.0;
  double max_weight = 0.0;  ///< Largest final-stage likelihood ratio phi/q [-] (importance sampling; 1 otherwise).
  /// Plain Monte-Carlo evaluations for the same CoV: (1 - p) / (p CoV^2);
  /// 0 when p or CoV is 0 or not finite.
  double plain_mc_evaluations = 0.0;
  /// plain_mc_evaluations / evaluations [-]; 0 when either is 0.
  double variance_reduction = 0.0;
  /// Subset simulation stopped before reaching the failure domain: the level
  /// b_m > 0 it reached; `upper` then bounds P(g <= b_m) >= P_F. NaN otherwise.
  double unfinished_level = std::numeric_limits<double>::quiet_NaN();
};

/// Fills the interval, plain-MC equivalent and variance reduction of
/// `estimate` from its probability, cov, confidence and evaluations.
void CompleteRareEventEstimate(RareEventEstimate* estimate);

/// One-sided bound of `estimate` at `confidence` in (0, 1): the upper bound
/// p exp(z s) (upper = true) or the lower p exp(-z s), z = Phi^-1(confidence),
/// s = sqrt(ln(1 + CoV^2)). With no failure seen: upper 1 (or the
/// unfinished level's bound), lower 0.
/// @throws std::invalid_argument for a confidence outside (0, 1).
double RareEventBound(const RareEventEstimate& estimate, double confidence, bool upper);

/// The ask/tell protocol of both estimators. Ask() is the current batch;
/// each of its samples is told its margin once, in any order; when the whole
/// batch is told, the next batch is drawn. Every draw comes from a
/// RandomStream keyed by (seed, sample index, stream name), so the result
/// does not depend on the order of tells, and replaying the margins of
/// already evaluated samples into a fresh estimator with the same options
/// resumes the run exactly.
class RareEventEstimator {
 public:
  virtual ~RareEventEstimator() = default;
  RareEventEstimator() = default;
  RareEventEstimator(const RareEventEstimator&) = default;
  RareEventEstimator& operator=(const RareEventEstimator&) = default;
  RareEventEstimator(RareEventEstimator&&) = default;
  RareEventEstimator& operator=(RareEventEstimator&&) = default;

  /// The current batch; empty once finished.
  virtual std::span<const RareEventSample> Ask() const = 0;
  /// Tells the margin g(z) [metric unit; <= 0 is failure] of the current
  /// batch's sample `sample_index`.
  /// @throws std::invalid_argument for an index not in the current batch, one
  /// already told, or a margin that is NaN.
  virtual void Tell(long sample_index, double margin) = 0;
  /// Whether the current batch's sample `sample_index` was told (false outside the batch).
  virtual bool IsTold(long sample_index) const = 0;
  virtual bool Finished() const = 0;
  /// The estimate so far (final once Finished()).
  virtual RareEventEstimate Result() const = 0;
};

/// Whether sample `sample_index` of `batch` has a margin in `margins`
/// (margins[i] belongs to batch[i], NaN = not told; false outside the batch).
bool IsBatchSampleTold(std::span<const RareEventSample> batch, const std::vector<double>& margins, long sample_index);

/// Stores `margin` of sample `sample_index` of `batch` in `margins` and
/// counts it in `*told`; returns true when every sample of the batch is told.
/// @throws std::invalid_argument, prefixed with `estimator`, for an index not
/// in the batch, a NaN margin, or a sample already told.
bool TellBatchSample(std::span<const RareEventSample> batch, std::vector<double>& margins, long* told,
                     long sample_index, double margin, const char* estimator);

/// Runs `estimator` to the end, evaluating every sample not yet told, batch by batch, with `margin`.
RareEventEstimate RunRareEventEstimator(RareEventEstimator& estimator,
                                        const std::function<double(std::span<const double>)>& margin);

}  // namespace ridgeline::results
