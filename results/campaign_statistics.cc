#include "results/campaign_statistics.h"
#include "results/flight_outcome.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ridgeline::results {

CampaignStatistics ComputeCampaignStatistics(const FlightTable& table, double confidence, double wilks_gamma,
                                             int bins) {
  CampaignStatistics statistics;
  statistics.campaign = table.campaign;
  statistics.seed = table.seed;
  statistics.confidence = confidence;
  statistics.wilks_gamma = wilks_gamma;
  const std::vector<std::string> metric_names = table.MetricNames();
  const std::vector<std::string> failure_names = table.FailureNames();
  const std::vector<std::string> parameter_names = table.ParameterNames();
  for (const std::string& variant : table.variants) {
    const std::vector<const FlightRow*> rows = table.RowsOf(variant);
    VariantStatistics variant_statistics;
    variant_statistics.variant = variant;
    variant_statistics.flights = static_cast<long>(rows.size());
    variant_statistics.left_world = static_cast<long>(std::count_if(
        rows.begin(), rows.end(), [](const FlightRow* row) { return row->outcome == FlightOutcome::kLeftWorld; }));
    const long trials = variant_statistics.flights - MissingEvidence(rows);
    for (const std::string& metric : metric_names) {
      variant_statistics.metrics.push_back(SummariseMetric(metric, table.Values(variant, metric), confidence));
    }
    for (const std::string& failure : failure_names) {
      long count = 0;
      for (const FlightRow* row : rows) {
        const auto found = row->failures.find(failure);
        if (found != row->failures.end() && found->second) ++count;
      }
      variant_statistics.rates.push_back(SummariseRate(failure, count, trials, confidence));
    }
    variant_statistics.wilks = SummariseWilks(wilks_gamma, confidence, static_cast<long>(rows.size()));
    statistics.variants.push_back(variant_statistics);

    for (const std::string& parameter : parameter_names) {
      double low = std::numeric_limits<double>::infinity();
      double high = -low;
      for (const FlightRow* row : rows) {
        const auto found = row->parameters.find(parameter);
        if (found == row->parameters.end()) continue;
        low = std::min(low, found->second);
        high = std::max(high, found->second);
      }
      if (!(low <= high)) continue;
      const double width = high > low ? (high - low) / bins : 1.0;
      for (const std::string& metric : metric_names) {
        BinnedMetric binned{variant, parameter, metric, {}};
        std::vector<std::vector<double>> values(static_cast<std::size_t>(bins));
        for (const FlightRow* row : rows) {
          const auto parameter_value = row->parameters.find(parameter);
          const auto metric_value = row->metrics.find(metric);
          if (parameter_value == row->parameters.end() || metric_value == row->metrics.end() ||
              !std::isfinite(metric_value->second)) {
            continue;
          }
          const auto bin = std::min(bins - 1, static_cast<int>((parameter_value->second - low) / width));
          values[static_cast<std::size_t>(bin)].push_back(metric_value->second);
        }
        for (int b = 0; b < bins; ++b) {
          std::vector<double>& in_bin = values[static_cast<std::size_t>(b)];
          ParameterBin bin;
          bin.lower = low + b * width;
          bin.upper = low + (b + 1) * width;
          bin.count = static_cast<long>(in_bin.size());
          const double nan = std::numeric_limits<double>::quiet_NaN();
          bin.mean = in_bin.empty() ? nan : Mean(in_bin);
          bin.median = in_bin.empty() ? nan : Median(in_bin);
          bin.max = in_bin.empty() ? nan : *std::max_element(in_bin.begin(), in_bin.end());
          binned.bins.push_back(bin);
        }
        statistics.binned.push_back(binned);
      }
    }
  }
  return statistics;
}

nlohmann::json JsonNumber(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json ToJson(const MetricSummary& summary) {
  nlohmann::json json;
  json["count"] = summary.count;
  json["mean"] = JsonNumber(summary.count > 0 ? summary.mean : std::nan(""));
  json["sd"] = JsonNumber(summary.count > 0 ? summary.standard_deviation : std::nan(""));
  json["min"] = JsonNumber(summary.count > 0 ? summary.min : std::nan(""));
  json["max"] = JsonNumber(summary.count > 0 ? summary.max : std::nan(""));
  json["confidence"] = summary.confidence;
  json["quantiles"] = nlohmann::json::array();
  for (const QuantileSummary& quantile : summary.quantiles) {
    json["quantiles"].push_back({{"p", quantile.p},
                                 {"value", JsonNumber(quantile.value)},
                                 {"lower", JsonNumber(quantile.interval.lower)},
                                 {"upper", JsonNumber(quantile.interval.upper)}});
  }
  return json;
}

nlohmann::json ToJson(const RateSummary& summary) {
  return {
      {"failures", summary.failures},       {"trials", summary.trials},           {"rate", summary.rate},
      {"upper_bound", summary.upper_bound}, {"lower_bound", summary.lower_bound}, {"confidence", summary.confidence}};
}

nlohmann::json ToJson(const CampaignStatistics& statistics) {
  nlohmann::json json;
  json["campaign"] = statistics.campaign;
  json["seed"] = statistics.seed;
  json["confidence"] = statistics.confidence;
  json["wilks_gamma"] = statistics.wilks_gamma;
  json["variants"] = nlohmann::json::object();
  for (const VariantStatistics& variant : statistics.variants) {
    nlohmann::json entry;
    entry["flights"] = variant.flights;
    entry["left_world"] = variant.left_world;
    for (const MetricSummary& metric : variant.metrics) entry["metrics"][metric.metric] = ToJson(metric);
    for (const RateSummary& rate : variant.rates) entry["failure_rates"][rate.name] = ToJson(rate);
    entry["wilks"] = {{"gamma", variant.wilks.gamma},
                      {"beta", variant.wilks.beta},
                      {"flights_needed_worst", variant.wilks.flights_needed_worst},
                      {"flights_needed_second_worst", variant.wilks.flights_needed_second},
                      {"flights_needed_third_worst", variant.wilks.flights_needed_third},
                      {"flights_available", variant.wilks.flights_available},
                      {"enough", variant.wilks.enough}};
    json["variants"][variant.variant] = entry;
  }
  json["binned"] = nlohmann::json::array();
  for (const BinnedMetric& binned : statistics.binned) {
    nlohmann::json bins = nlohmann::json::array();
    for (const ParameterBin& bin : binned.bins) {
      bins.push_back({{"lower", bin.lower},
                      {"upper", bin.upper},
                      {"count", bin.count},
                      {"mean", JsonNumber(bin.mean)},
                      {"median", JsonNumber(bin.median)},
                      {"max", JsonNumber(bin.max)}});
    }
    json["binned"].push_back(
        {{"variant", binned.variant}, {"parameter", binned.parameter}, {"metric", binned.metric}, {"bins", bins}});
  }
  return json;
}

}  // namespace ridgeline::results
