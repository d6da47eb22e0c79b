#pragma once
/// @file
/// Paired comparison of two sets of flights that share their random streams
/// (common random numbers: flight k of each used the streams of (seed, k)).
/// Differences are candidate - baseline (docs/statistics.md).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/flight_table.h"
#include "results/statistics.h"

namespace ridgeline::results {

/// Two-sided Wilcoxon signed-rank test of `differences` (zeros dropped,
/// average ranks for ties). Exact null distribution when n <= 50 and no ties,
/// else the normal approximation with tie correction and continuity correction.
struct WilcoxonResult {
  long n = 0;            ///< Non-zero differences.
  double w_plus = 0.0;   ///< Sum of ranks of positive differences.
  double w_minus = 0.0;  ///< Sum of ranks of negative differences.
  double p_value = 1.0;  ///< Two-sided.
  bool exact = false;
};
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences);

/// Exact two-sided McNemar test on the discordant pairs: b = failed only in
/// the baseline, c = failed only in the candidate; p = min(1, 2 P(K <= min(b,c))),
/// K ~ Binomial(b + c, 1/2); 1 when b + c == 0.
double McNemarExactP(long b, long c);

struct MetricComparison {
  std::string metric;
  long pairs = 0;  ///< Flights with a finite value in both.
  double baseline_mean = 0.0;
  double candidate_mean = 0.0;
  double mean_difference = 0.0;    ///< Mean of the paired differences.
  Interval mean_interval;          ///< Percentile bootstrap of the mean difference.
  double median_difference = 0.0;  ///< Median of the paired differences.
  Interval median_interval;        ///< Percentile bootstrap of the median difference.
  WilcoxonResult wilcoxon;
};

struct FailureComparison {
  std::string failure;
  long both_pass = 0;
  long baseline_only = 0;   ///< Failed in the baseline only (b).
  long candidate_only = 0;  ///< Failed in the candidate only (c).
  long both_fail = 0;
  double mcnemar_p = 1.0;
};

struct ComparisonReport {
  std::string baseline;  ///< Label, e.g. "pid" or "A:pid".
  std::string candidate;
  double confidence = 0.95;
  int resamples = 0;
  std::vector<MetricComparison> metrics;
  std::vector<FailureComparison> failures;
};

struct ComparisonOptions {
  double confidence = 0.95;  ///< Of the bootstrap intervals.
  int resamples = 2000;      ///< Bootstrap resamples.
};

/// Compares `candidate` with `baseline` rows, paired by flight index (flights
/// present in only one side are left out). Bootstrap streams derive from `seed`.
ComparisonReport ComparePaired(const std::vector<const FlightRow*>& baseline,
                               const std::vector<const FlightRow*>& candidate, const std::string& baseline_label,
                               const std::string& candidate_label, std::uint64_t seed,
                               const ComparisonOptions& options = {});

/// Every variant of `table` against `baseline_variant`.
std::vector<ComparisonReport> CompareVariants(const FlightTable& table, const std::string& baseline_variant,
                                              const ComparisonOptions& options = {});

/// Each variant of `candidate` against the same variant of `baseline`.
/// @throws InputError when the campaigns differ in spec or seed.
std::vector<ComparisonReport> CompareCampaigns(const FlightTable& baseline, const FlightTable& candidate,
                                               const ComparisonOptions& options = {});

nlohmann::json ToJson(const std::vector<ComparisonReport>& reports);
std::string ToMarkdown(const std::vector<ComparisonReport>& reports);

}  // namespace ridgeline::results
