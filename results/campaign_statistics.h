#pragma once
/// @file
/// Statistics of every metric and failure mode of every variant of a
/// FlightTable (docs/statistics.md), and their JSON form (summary.json).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/flight_table.h"
#include "results/statistics.h"

namespace ridgeline::results {

struct VariantStatistics {
  std::string variant;
  long flights = 0;
  long left_world = 0;                 ///< Flights that left their world (no evidence: in no statistic or rate).
  std::vector<MetricSummary> metrics;  ///< One per metric name, sorted by name.
  std::vector<RateSummary> rates;      ///< One per failure mode (one-sided Clopper-Pearson).
  WilksSummary wilks;                  ///< Worst-of-n check at (wilks_gamma, confidence).
};

/// Metric against one dispersed parameter, binned into equal-width bins.
struct ParameterBin {
  double lower = 0.0;  ///< Parameter range of the bin.
  double upper = 0.0;
  long count = 0;     ///< Flights in the bin with a finite metric.
  double mean = 0.0;  ///< Of the metric; NaN when count == 0.
  double median = 0.0;
  double max = 0.0;
};
struct BinnedMetric {
  std::string variant;
  std::string parameter;
  std::string metric;
  std::vector<ParameterBin> bins;
};

struct CampaignStatistics {
  std::string campaign;
  std::uint64_t seed = 0;
  double confidence = 0.95;
  double wilks_gamma = 0.95;
  std::vector<VariantStatistics> variants;
  std::vector<BinnedMetric> binned;  ///< Every (variant, parameter, metric).
};

/// Computes everything; `bins` equal-width bins per parameter.
CampaignStatistics ComputeCampaignStatistics(const FlightTable& table, double confidence = 0.95,
                                             double wilks_gamma = 0.95, int bins = 5);

nlohmann::json ToJson(const CampaignStatistics& statistics);
nlohmann::json ToJson(const MetricSummary& summary);
nlohmann::json ToJson(const RateSummary& summary);
/// Number, or null when not finite (JSON has no infinities).
nlohmann::json JsonNumber(double value);

}  // namespace ridgeline::results
