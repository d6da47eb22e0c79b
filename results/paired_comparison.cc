#include "results/paired_comparison.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "results/campaign_statistics.h"
#include "results/flight_outcome.h"
#include "results/number_format.h"

namespace ridgeline::results {

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences) {
  WilcoxonResult result;
  std::vector<double> nonzero;
  for (double d : differences) {
    if (std::isfinite(d) && d != 0.0) nonzero.push_back(d);
  }
  const std::size_t n = nonzero.size();
  result.n = static_cast<long>(n);
  if (n == 0) return result;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::abs(nonzero[a]) < std::abs(nonzero[b]); });
  std::vector<double> ranks(n);
  double tie_term = 0.0;
  bool ties = false;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(nonzero[order[j + 1]]) == std::abs(nonzero[order[i]])) ++j;
    const double average = (static_cast<double>(i + j) + 2.0) / 2.0;  // ranks are 1-based
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = average;
    const double t = static_cast<double>(j - i + 1);
    if (j > i) ties = true;
    tie_term += t * t * t - t;
    i = j + 1;
  }
  for (std::size_t i = 0; i < n; ++i) (nonzero[i] > 0.0 ? result.w_plus : result.w_minus) += ranks[i];
  const double w = std::min(result.w_plus, result.w_minus);
  const double dn = static_cast<double>(n);
  if (!ties && n <= 50) {
    // Exact: number of subsets of {1..n} with rank sum s, by dynamic programming.
    const std::size_t max_sum = n * (n + 1) / 2;
    std::vector<double> count(max_sum + 1, 0.0);
    count[0] = 1.0;
    for (std::size_t r = 1; r <= n; ++r) {
      for (std::size_t s = max_sum; s >= r; --s) count[s] += count[s - r];
    }
    double tail = 0.0;
    for (std::size_t s = 0; s <= static_cast<std::size_t>(w); ++s) tail += count[s];
    result.p_value = std::min(1.0, 2.0 * tail / std::pow(2.0, dn));
    result.exact = true;
    return result;
  }
  const double mean = dn * (dn + 1.0) / 4.0;
  const double variance = dn * (dn + 1.0) * (2.0 * dn + 1.0) / 24.0 - tie_term / 48.0;
  if (variance <= 0.0) return result;
  const double z = (std::abs(result.w_plus - mean) - 0.5) / std::sqrt(variance);
  result.p_value = std::min(1.0, std::erfc(std::max(0.0, z) / std::sqrt(2.0)));
  return result;
}

double McNemarExactP(long b, long c) {
  if (b + c == 0) return 1.0;
  return std::min(1.0, 2.0 * BinomialCdf(std::min(b, c), b + c, 0.5));
}

ComparisonReport ComparePaired(const std::vector<const FlightRow*>& baseline,
                               const std::vector<const FlightRow*>& candidate, const std::string& baseline_label,
                               const std::string& candidate_label, std::uint64_t seed,
                               const ComparisonOptions& options) {
  ComparisonReport report;
  report.baseline = baseline_label;
  report.candidate = candidate_label;
  report.confidence = options.confidence;
  report.resamples = options.resamples;
  std::map<long, const FlightRow*> baseline_by_flight;
  for (const FlightRow* row : baseline) baseline_by_flight[row->flight] = row;
  std::vector<std::pair<const FlightRow*, const FlightRow*>> pairs;
  for (const FlightRow* row : candidate) {
    const auto found = baseline_by_flight.find(row->flight);
    // A pair with a flight that is no evidence (left its world) compares nothing.
    if (found != baseline_by_flight.end() && IsEvidence(found->second->outcome) && IsEvidence(row->outcome)) {
      pairs.emplace_back(found->second, row);
    }
  }
  std::map<std::string, bool> metric_names;
  std::map<std::string, bool> failure_names;
  for (const auto& [a, b] : pairs) {
    for (const auto& entry : a->metrics) metric_names[entry.first] = true;
    for (const auto& entry : a->failures) failure_names[entry.first] = true;
  }
  for (const auto& [metric, unused] : metric_names) {
    MetricComparison comparison;
    comparison.metric = metric;
    std::vector<double> differences;
    std::vector<double> a_values;
    std::vector<double> b_values;
    for (const auto& [a, b] : pairs) {
      const auto found_a = a->metrics.find(metric);
      const auto found_b = b->metrics.find(metric);
      if (found_a == a->metrics.end() || found_b == b->metrics.end()) continue;
      if (!std::isfinite(found_a->second) || !std::isfinite(found_b->second)) continue;
      a_values.push_back(found_a->second);
      b_values.push_back(found_b->second);
      differences.push_back(found_b->second - found_a->second);
    }
    comparison.pairs = static_cast<long>(differences.size());
    if (!differences.empty()) {
      comparison.baseline_mean = Mean(a_values);
      comparison.candidate_mean = Mean(b_values);
      comparison.mean_difference = Mean(differences);
      comparison.median_difference = Median(differences);
      const std::string stream = "compare." + baseline_label + "." + candidate_label + "." + metric;
      comparison.mean_interval =
          BootstrapInterval(differences, Mean, options.confidence, options.resamples, seed, stream + ".mean");
      comparison.median_interval = BootstrapInterval(
          differences, [](const std::vector<double>& values) { return Median(values); }, options.confidence,
          options.resamples, seed, stream + ".median");
      comparison.wilcoxon = WilcoxonSignedRank(differences);
    }
    report.metrics.push_back(comparison);
  }
  for (const auto& [failure, unused] : failure_names) {
    FailureComparison comparison;
    comparison.failure = failure;
    for (const auto& [a, b] : pairs) {
      const bool fail_a = a->failures.count(failure) != 0 && a->failures.at(failure);
      const bool fail_b = b->failures.count(failure) != 0 && b->failures.at(failure);
      if (fail_a && fail_b) ++comparison.both_fail;
      if (fail_a && !fail_b) ++comparison.baseline_only;
      if (!fail_a && fail_b) ++comparison.candidate_only;
      if (!fail_a && !fail_b) ++comparison.both_pass;
    }
    comparison.mcnemar_p = McNemarExactP(comparison.baseline_only, comparison.candidate_only);
    report.failures.push_back(comparison);
  }
  return report;
}

std::vector<ComparisonReport> CompareVariants(const FlightTable& table, const std::string& baseline_variant,
                                              const ComparisonOptions& options) {
  if (std::find(table.variants.begin(), table.variants.end(), baseline_variant) == table.variants.end()) {
    throw InputError("no variant \"" + baseline_variant + "\" in campaign " + table.campaign);
  }
  std::vector<ComparisonReport> reports;
  for (const std::string& variant : table.variants) {
    if (variant == baseline_variant) continue;
    reports.push_back(ComparePaired(table.RowsOf(baseline_variant), table.RowsOf(variant), baseline_variant, variant,
                                    table.seed, options));
  }
  return reports;
}

std::vector<ComparisonReport> CompareCampaigns(const FlightTable& baseline, const FlightTable& candidate,
                                               const ComparisonOptions& options) {
  if (baseline.seed != candidate.seed) {
    throw InputError("campaigns have different seeds (" + std::to_string(baseline.seed) + " vs " +
                     std::to_string(candidate.seed) + "): flights are not paired");
  }
  if (baseline.spec_json != candidate.spec_json) {
    throw InputError("campaigns have different resolved specs (manifest.json /spec): refusing to compare");
  }
  if (baseline.inputs_json != candidate.inputs_json) {
    throw InputError("campaigns read input files of different contents (manifest.json /inputs: " +
                     baseline.inputs_json + " vs " + candidate.inputs_json + "): refusing to compare");
  }
  std::vector<ComparisonReport> reports;
  for (const std::string& variant : baseline.variants) {
    reports.push_back(ComparePaired(baseline.RowsOf(variant), candidate.RowsOf(variant), "A:" + variant, "B:" + variant,
                                    baseline.seed, options));
  }
  return reports;
}

nlohmann::json ToJson(const std::vector<ComparisonReport>& reports) {
  nlohmann::json json = nlohmann::json::array();
  for (const ComparisonReport& report : reports) {
    nlohmann::json entry = {{"baseline", report.baseline},
                            {"candidate", report.candidate},
                            {"confidence", report.confidence},
                            {"resamples", report.resamples}};
    entry["metrics"] = nlohmann::json::object();
    for (const MetricComparison& m : report.metrics) {
      entry["metrics"][m.metric] = {
          {"pairs", m.pairs},
          {"baseline_mean", JsonNumber(m.baseline_mean)},
          {"candidate_mean", JsonNumber(m.candidate_mean)},
          {"mean_difference", JsonNumber(m.mean_difference)},
          {"mean_difference_interval", {JsonNumber(m.mean_interval.lower), JsonNumber(m.mean_interval.upper)}},
          {"median_difference", JsonNumber(m.median_difference)},
          {"median_difference_interval", {JsonNumber(m.median_interval.lower), JsonNumber(m.median_interval.upper)}},
          {"wilcoxon",
           {{"n", m.wilcoxon.n},
            {"w_plus", m.wilcoxon.w_plus},
            {"w_minus", m.wilcoxon.w_minus},
            {"p_value", m.wilcoxon.p_value},
            {"exact", m.wilcoxon.exact}}}};
    }
    entry["failures"] = nlohmann::json::object();
    for (const FailureComparison& f : report.failures) {
      entry["failures"][f.failure] = {{"both_pass", f.both_pass},
                                      {"baseline_only", f.baseline_only},
                                      {"candidate_only", f.candidate_only},
                                      {"both_fail", f.both_fail},
                                      {"mcnemar_p", f.mcnemar_p}};
    }
    json.push_back(entry);
  }
  return json;
}

namespace {
std::string Format(double value) { return std::isfinite(value) ? FormatNumber(value) : "-"; }
}  // namespace

std::string ToMarkdown(const std::vector<ComparisonReport>& reports) {
  std::ostringstream out;
  for (const ComparisonReport& report : reports) {
    out << "### " << report.candidate << " vs " << report.baseline << " (paired, candidate - baseline)\n\n";
    out << "| metric | pairs | baseline mean | candidate mean | mean diff | " << Format(report.confidence * 100)
        << "% CI | median diff | " << Format(report.confidence * 100) << "% CI | Wilcoxon p |\n";
    out << "|---|---|---|---|---|---|---|---|---|\n";
    for (const MetricComparison& m : report.metrics) {
      if (m.pairs == 0) continue;
      out << "| " << m.metric << " | " << m.pairs << " | " << Format(m.baseline_mean) << " | "
          << Format(m.candidate_mean) << " | " << Format(m.mean_difference) << " | [" << Format(m.mean_interval.lower)
          << ", " << Format(m.mean_interval.upper) << "] | " << Format(m.median_difference) << " | ["
          << Format(m.median_interval.lower) << ", " << Format(m.median_interval.upper) << "] | "
          << (m.wilcoxon.n == 0 ? std::string("- (all equal)")
                                : Format(m.wilcoxon.p_value) + (m.wilcoxon.exact ? "" : " (normal)"))
          << " |\n";
    }
    out << "\n| failure | both pass | baseline only | candidate only | both fail | McNemar p |\n";
    out << "|---|---|---|---|---|---|\n";
    for (const FailureComparison& f : report.failures) {
      out << "| " << f.failure << " | " << f.both_pass << " | " << f.baseline_only << " | " << f.candidate_only << " | "
          << f.both_fail << " | " << Format(f.mcnemar_p) << " |\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace ridgeline::results
