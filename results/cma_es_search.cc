#include "results/cma_es_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/random_stream.h"

namespace ridgeline::results {
namespace {

constexpr const char* kStreamName = "rare/cma_es";
constexpr const char* kName = "CMA-ES search";

void Require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument(std::string(kName) + ": " + what);
}

}  // namespace

long CmaEsDefaultPopulation(int dimension) {
  return 4 + static_cast<long>(std::floor(3.0 * std::log(static_cast<double>(dimension))));
}

void ValidateCmaEsOptions(const CmaEsOptions& options) {
  Require(options.dimension >= 1 && options.dimension <= kMaxRareEventDimension,
          "dimension must be in 1.." + std::to_string(kMaxRareEventDimension));
  Require(options.population == 0 || (options.population >= 2 && options.population <= kMaxRareEventBatch),
          "population must be 0 (default) or in 2.." + std::to_string(kMaxRareEventBatch));
  const long lambda = options.population > 0 ? options.population : CmaEsDefaultPopulation(options.dimension);
  Require(options.budget >= lambda, "budget must be >= one generation (" + std::to_string(lambda) + ")");
  Require(options.initial_step > 0.0 && std::isfinite(options.initial_step), "initial_step must be finite and > 0");
}

CmaEsSearch::CmaEsSearch(const CmaEsOptions& options) : options_(options) {
  ValidateCmaEsOptions(options_);
  const int d = options_.dimension;
  const auto n = static_cast<double>(d);
  lambda_ = options_.population > 0 ? options_.population : CmaEsDefaultPopulation(d);
  mu_ = lambda_ / 2;
  weights_.resize(static_cast<std::size_t>(mu_));
  for (long i = 0; i < mu_; ++i) {
    weights_[static_cast<std::size_t>(i)] =
        std::log(0.5 * static_cast<double>(lambda_ + 1)) - std::log(static_cast<double>(i + 1));
  }
  const double total = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  double squares = 0.0;
  for (double& weight : weights_) {
    weight /= total;
    squares += weight * weight;
  }
  mu_eff_ = 1.0 / squares;
  c_c_ = (4.0 + mu_eff_ / n) / (n + 4.0 + 2.0 * mu_eff_ / n);
  c_s_ = (mu_eff_ + 2.0) / (n + mu_eff_ + 5.0);
  c_1_ = 2.0 / ((n + 1.3) * (n + 1.3) + mu_eff_);
  c_mu_ = std::min(1.0 - c_1_, 2.0 * (mu_eff_ - 2.0 + 1.0 / mu_eff_) / ((n + 2.0) * (n + 2.0) + mu_eff_));
  d_s_ = 1.0 + 2.0 * std::max(0.0, std::sqrt((mu_eff_ - 1.0) / (n + 1.0)) - 1.0) + c_s_;
  chi_n_ = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  mean_ = Eigen::VectorXd::Zero(d);
  sigma_ = options_.initial_step;
  covariance_ = Eigen::MatrixXd::Identity(d, d);
  basis_ = Eigen::MatrixXd::Identity(d, d);
  scales_ = Eigen::VectorXd::Ones(d);
  path_c_ = Eigen::VectorXd::Zero(d);
  path_s_ = Eigen::VectorXd::Zero(d);
  DrawGeneration();
}

void CmaEsSearch::DrawGeneration() {
  batch_.clear();
  margins_.clear();
  told_ = 0;
  if (evaluations_ + lambda_ > options_.budget) return;
  const int d = options_.dimension;
  batch_.assign(static_cast<std::size_t>(lambda_), RareEventSample{});
  margins_.assign(batch_.size(), std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXd normal(d);
  for (RareEventSample& sample : batch_) {
    sample.index = next_index_++;
    RandomStream stream(options_.seed, static_cast<std::uint64_t>(sample.index), kStreamName);
    for (int k = 0; k < d; ++k) normal[k] = stream.Normal();
    const Eigen::VectorXd x = mean_ + sigma_ * (basis_ * scales_.cwiseProduct(normal));
    sample.z.assign(x.data(), x.data() + d);
  }
}

bool CmaEsSearch::IsTold(long sample_index) const { return IsBatchSampleTold(batch_, margins_, sample_index); }

void CmaEsSearch::Tell(long sample_index, double margin) {
  const bool complete = TellBatchSample(batch_, margins_, &told_, sample_index, margin, kName);
  ++evaluations_;
  if (margin <= 0.0) ++failures_;
  if (!complete) return;
  Update();
  ++generations_;
  DrawGeneration();
}

void CmaEsSearch::Update() {
  const int d = options_.dimension;
  std::vector<std::size_t> order(batch_.size());
  std::iota(order.begin(), order.end(), 0);
  // Ascending margin; equal margins by index, so the order of tells does not matter.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double margin_a = margins_[a];
    const double margin_b = margins_[b];
    return margin_a != margin_b ? margin_a < margin_b : a < b;
  });
  const Eigen::VectorXd old_mean = mean_;
  Eigen::VectorXd new_mean = Eigen::VectorXd::Zero(d);
  std::vector<Eigen::VectorXd> steps(static_cast<std::size_t>(mu_));
  for (long i = 0; i < mu_; ++i) {
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(batch_[order[static_cast<std::size_t>(i)]].z.data(), d);
    new_mean += weights_[static_cast<std::size_t>(i)] * x;
    steps[static_cast<std::size_t>(i)] = (x - old_mean) / sigma_;
  }
  mean_ = new_mean;
  const Eigen::VectorXd shift = (mean_ - old_mean) / sigma_;
  const Eigen::MatrixXd inverse_root = basis_ * scales_.cwiseInverse().asDiagonal() * basis_.transpose();
  path_s_ = (1.0 - c_s_) * path_s_ + std::sqrt(c_s_ * (2.0 - c_s_) * mu_eff_) * (inverse_root * shift);
  const double generation = static_cast<double>(generations_ + 1);
  const double path_s_norm = path_s_.norm();
  const bool h_s = path_s_norm / std::sqrt(1.0 - std::pow(1.0 - c_s_, 2.0 * generation)) <
                   (1.4 + 2.0 / (static_cast<double>(d) + 1.0)) * chi_n_;
  path_c_ = (1.0 - c_c_) * path_c_ + (h_s ? std::sqrt(c_c_ * (2.0 - c_c_) * mu_eff_) : 0.0) * shift;
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(d, d);
  for (long i = 0; i < mu_; ++i) {
    const Eigen::VectorXd& y = steps[static_cast<std::size_t>(i)];
    rank_mu.noalias() += weights_[static_cast<std::size_t>(i)] * y * y.transpose();
  }
  const double correction = h_s ? 0.0 : c_c_ * (2.0 - c_c_);
  covariance_ = (1.0 - c_1_ - c_mu_) * covariance_ + c_1_ * (path_c_ * path_c_.transpose() + correction * covariance_) +
                c_mu_ * rank_mu;
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  sigma_ *= std::exp((c_s_ / d_s_) * (path_s_norm / chi_n_ - 1.0));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance_);
  basis_ = eigen.eigenvectors();
  scales_ = eigen.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
}

RareEventEstimate CmaEsSearch::Result() const {
  RareEventEstimate estimate;
  estimate.outcome = RareEventOutcome::kBudgetExhausted;
  estimate.probability = 0.0;
  estimate.cov = std::numeric_limits<double>::infinity();
  estimate.evaluations = evaluations_;
  estimate.failures = failures_;
  estimate.stages = generations_;
  CompleteRareEventEstimate(&estimate);
  return estimate;
}

}  // namespace ridgeline::results
