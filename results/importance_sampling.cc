#include "results/importance_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/random_stream.h"

namespace ridgeline::results {
namespace {

constexpr const char* kStreamName = "rare/ce_is";
/// Added to the CE covariance's diagonal so its factor exists [-].
constexpr double kCovarianceFloor = 1e-6;

void Require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("cross-entropy importance sampling: " + what);
}

double LogStandardNormal(const Eigen::VectorXd& z) {
  return -0.5 * z.squaredNorm() - 0.5 * static_cast<double>(z.size()) * std::log(2.0 * std::numbers::pi);
}

double LogSumExp(double a, double b) {
  const double high = std::max(a, b);
  if (high == -std::numeric_limits<double>::infinity()) return high;
  return high + std::log(std::exp(a - high) + std::exp(b - high));
}

}  // namespace

void ValidateCrossEntropyOptions(const CrossEntropyOptions& options) {
  Require(options.dimension >= 1 && options.dimension <= kMaxRareEventDimension,
          "dimension must be in 1.." + std::to_string(kMaxRareEventDimension));
  Require(options.samples_per_stage >= 10 && options.samples_per_stage <= kMaxRareEventBatch,
          "samples_per_stage must be in 10.." + std::to_string(kMaxRareEventBatch));
  Require(options.rho > 0.0 && options.rho <= 0.5, "rho must be in (0, 0.5]");
  Require(options.smoothing > 0.0 && options.smoothing <= 1.0, "smoothing must be in (0, 1]");
  Require(options.min_variance > 0.0 && options.min_variance <= 1.0, "min_variance must be in (0, 1]");
  Require(options.defensive_weight > 0.0 && options.defensive_weight < 1.0, "defensive_weight must be in (0, 1)");
  Require(options.max_adaptive_stages >= 1, "max_adaptive_stages must be >= 1");
  Require(options.budget >= options.samples_per_stage, "budget must be >= samples_per_stage");
  Require(options.target_cov >= 0.0 && std::isfinite(options.target_cov), "target_cov must be finite and >= 0");
  Require(options.confidence > 0.0 && options.confidence < 1.0, "confidence must be in (0, 1)");
  Require(options.level_floor <= 0.0, "level_floor must be <= 0");
}

CrossEntropyImportanceSampling::CrossEntropyImportanceSampling(const CrossEntropyOptions& options) : options_(options) {
  ValidateCrossEntropyOptions(options_);
  const int d = options_.dimension;
  SetProposal(Eigen::VectorXd::Zero(d), Eigen::MatrixXd::Identity(d, d));
  // Without room for one adaptive stage and one final batch, sample the final
  // mixture at once (q_CE = phi: plain Monte Carlo).
  if (2 * options_.samples_per_stage > options_.budget) phase_ = Phase::kFinal;
  DrawBatch();
}

void CrossEntropyImportanceSampling::SetProposal(const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  mean_ = mean;
  // Eigenvalues below the floor are raised to it (the fit collapses otherwise).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (covariance + covariance.transpose()));
  const Eigen::VectorXd values = eigen.eigenvalues().cwiseMax(options_.min_variance);
  covariance_ = eigen.eigenvectors() * values.asDiagonal() * eigen.eigenvectors().transpose();
  Eigen::LLT<Eigen::MatrixXd> factor(covariance_);
  double floor = kCovarianceFloor;
  while (factor.info() != Eigen::Success) {
    covariance_.diagonal().array() += floor;
    floor *= 10.0;
    factor.compute(covariance_);
  }
  cholesky_ = factor.matrixL();
  log_det_cholesky_ = cholesky_.diagonal().array().log().sum();
}

double CrossEntropyImportanceSampling::LogProposal(const Eigen::VectorXd& z) const {
  const Eigen::VectorXd standard = cholesky_.triangularView<Eigen::Lower>().solve(z - mean_);
  return LogStandardNormal(standard) - log_det_cholesky_;
}

void CrossEntropyImportanceSampling::DrawBatch() {
  const int d = options_.dimension;
  long size = options_.samples_per_stage;
  if (phase_ == Phase::kFinal) size = std::min(size, options_.budget - evaluations_);
  batch_.assign(static_cast<std::size_t>(size), RareEventSample{});
  margins_.assign(batch_.size(), std::numeric_limits<double>::quiet_NaN());
  told_ = 0;
  const double log_alpha = std::log(options_.defensive_weight);
  const double log_one_minus_alpha = std::log1p(-options_.defensive_weight);
  Eigen::VectorXd normal(d);
  for (RareEventSample& sample : batch_) {
    sample.index = next_index_++;
    RandomStream stream(options_.seed, static_cast<std::uint64_t>(sample.index), kStreamName);
    const bool from_phi = phase_ == Phase::kFinal && stream.Uniform() < options_.defensive_weight;
    for (int k = 0; k < d; ++k) normal[k] = stream.Normal();
    const Eigen::VectorXd z = from_phi ? normal : Eigen::VectorXd(mean_ + cholesky_ * normal);
    const double log_phi = LogStandardNormal(z);
    const double log_q_ce = from_phi ? LogProposal(z) : LogStandardNormal(normal) - log_det_cholesky_;
    const double log_q =
        phase_ == Phase::kFinal ? LogSumExp(log_alpha + log_phi, log_one_minus_alpha + log_q_ce) : log_q_ce;
    sample.z.assign(z.data(), z.data() + d);
    sample.log_likelihood_ratio = log_phi - log_q;
  }
}

bool CrossEntropyImportanceSampling::IsTold(long sample_index) const {
  return IsBatchSampleTold(batch_, margins_, sample_index);
}

void CrossEntropyImportanceSampling::Tell(long sample_index, double margin) {
  const bool complete =
      TellBatchSample(batch_, margins_, &told_, sample_index, margin, "cross-entropy importance sampling");
  ++evaluations_;
  if (margin <= 0.0) ++failures_;
  if (!complete) return;
  ++stages_;
  if (phase_ == Phase::kAdaptive) {
    FinishAdaptiveStage();
  } else {
    FinishFinalBatch();
  }
  if (phase_ == Phase::kDone) {
    batch_.clear();
    margins_.clear();
  } else {
    DrawBatch();
  }
}

void CrossEntropyImportanceSampling::FinishAdaptiveStage() {
  const int d = options_.dimension;
  std::vector<double> sorted = margins_;
  const auto rank = static_cast<std::size_t>(
      std::max<long>(1, static_cast<long>(std::ceil(options_.rho * static_cast<double>(sorted.size())))) - 1);
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(rank), sorted.end());
  const double level = std::max(options_.level_floor, sorted[rank]);
  levels_.push_back(level);

  // Weights phi / q_j of the elite, scaled by the largest (the fit is scale-free).
  double max_log = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < batch_.size(); ++i) {
    if (margins_[i] <= level) max_log = std::max(max_log, batch_[i].log_likelihood_ratio);
  }
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(d);
  double total = 0.0;
  std::vector<double> weights(batch_.size(), 0.0);
  for (std::size_t i = 0; i < batch_.size(); ++i) {
    if (margins_[i] > level) continue;
    weights[i] = std::exp(batch_[i].log_likelihood_ratio - max_log);
    total += weights[i];
    mean += weights[i] * Eigen::Map<const Eigen::VectorXd>(batch_[i].z.data(), d);
  }
  if (total > 0.0) {
    mean /= total;
    Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(d, d);
    for (std::size_t i = 0; i < batch_.size(); ++i) {
      if (weights[i] == 0.0) continue;
      const Eigen::VectorXd centred = Eigen::Map<const Eigen::VectorXd>(batch_[i].z.data(), d) - mean;
      covariance.noalias() += weights[i] * centred * centred.transpose();
    }
    covariance /= total;
    if (options_.covariance == CrossEntropyCovariance::kIdentity) covariance = Eigen::MatrixXd::Identity(d, d);
    const double s = options_.smoothing;
    SetProposal(s * mean + (1.0 - s) * mean_, s * covariance + (1.0 - s) * covariance_);
  }
  const bool reached = level <= options_.level_floor;
  const bool stage_cap = static_cast<long>(levels_.size()) >= options_.max_adaptive_stages;
  const bool budget_cap = evaluations_ + 2 * options_.samples_per_stage > options_.budget;
  if (reached || stage_cap || budget_cap) phase_ = Phase::kFinal;
}

void CrossEntropyImportanceSampling::FinishFinalBatch() {
  for (std::size_t i = 0; i < batch_.size(); ++i) {
    ++final_samples_;
    if (margins_[i] > 0.0) continue;
    const double weight = std::exp(batch_[i].log_likelihood_ratio);
    ++final_failures_;
    sum_weight_ += weight;
    sum_weight_squared_ += weight * weight;
    max_weight_ = std::max(max_weight_, weight);
  }
  const RareEventEstimate now = Result();
  const bool converged = final_failures_ > 0 && now.cov <= options_.target_cov;
  if (converged || evaluations_ >= options_.budget) phase_ = Phase::kDone;
}

RareEventEstimate CrossEntropyImportanceSampling::Result() const {
  RareEventEstimate estimate;
  estimate.confidence = options_.confidence;
  estimate.evaluations = evaluations_;
  estimate.failures = failures_;
  estimate.stages = stages_;
  estimate.max_weight = max_weight_;
  if (final_failures_ == 0 || final_samples_ == 0) {
    estimate.outcome = RareEventOutcome::kNoFailureSeen;
    estimate.probability = 0.0;
    estimate.cov = std::numeric_limits<double>::infinity();
  } else {
    const auto n = static_cast<double>(final_samples_);
    const double p = sum_weight_ / n;
    const double variance = std::max(0.0, (sum_weight_squared_ / n - p * p) / n);
    estimate.probability = p;
    estimate.cov = std::sqrt(variance) / p;
    estimate.effective_sample_size = sum_weight_ * sum_weight_ / sum_weight_squared_;
    estimate.outcome =
        estimate.cov <= options_.target_cov ? RareEventOutcome::kConverged : RareEventOutcome::kBudgetExhausted;
  }
  CompleteRareEventEstimate(&estimate);
  return estimate;
}

}  // namespace ridgeline::results
