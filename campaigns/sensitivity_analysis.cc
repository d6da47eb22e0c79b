#include "campaigns/sensitivity_analysis.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "campaigns/dispersion.h"
#include "campaigns/sampling_design.h"
#include "core/enum_names.h"
#include "results/flight_outcome.h"
#include "results/number_format.h"
#include "results/sensitivity_indices.h"

namespace ridgeline::campaigns {
namespace {

constexpr double kConfidence = 0.95;

nlohmann::json ToJson(const results::IndexEstimate& estimate) {
  return {{"value", estimate.value}, {"low", estimate.low}, {"high", estimate.high}};
}

/// The design's factors as DesignFactors computes them, from the resolved spec JSON.
std::vector<std::string> FactorsOf(const nlohmann::json& spec_json) {
  std::vector<DispersionSpec> dispersions;
  if (spec_json.contains("dispersions") && spec_json["dispersions"].is_object()) {
    for (const auto& [path, body] : spec_json["dispersions"].items()) {
      DispersionSpec dispersion;
      dispersion.path = path;
      const auto kind = body.contains("kind") && body["kind"].is_string()
                            ? ParseEnum<DispersionKind>(body["kind"].get<std::string>())
                            : std::nullopt;
      dispersion.kind = kind.value_or(DispersionKind::kUniform);
      if (body.contains("pick") && body["pick"].is_string()) dispersion.pick = body["pick"].get<std::string>();
      dispersions.push_back(dispersion);
    }
  }
  return DesignFactors(dispersions);
}

/// The flights of `variant` by index (nullptr: declared, no record).
std::vector<const results::FlightRow*> FlightsByIndex(const results::FlightTable& table, const std::string& variant) {
  const std::vector<const results::FlightRow*> rows = table.RowsOf(variant);
  long count = 0;
  for (const results::FlightRow* row : rows) count = std::max(count, row->flight + 1);
  const auto declared = table.declared_flights.find(variant);
  if (declared != table.declared_flights.end()) count = std::max(count, declared->second);
  std::vector<const results::FlightRow*> flights(static_cast<std::size_t>(count), nullptr);
  for (const results::FlightRow* row : rows) flights[static_cast<std::size_t>(row->flight)] = row;
  return flights;
}

/// Column `name` of every flight (NaN where the flight is no evidence or the value is missing).
std::vector<double> ColumnValues(const std::vector<const results::FlightRow*>& flights, const std::string& name,
                                 bool failure) {
  std::vector<double> values;
  values.reserve(flights.size());
  for (const results::FlightRow* row : flights) {
    double value = std::nan("");
    if (row != nullptr && results::IsEvidence(row->outcome)) {
      if (failure) {
        const auto found = row->failures.find(name);
        value = found != row->failures.end() && found->second ? 1.0 : 0.0;
      } else if (const auto found = row->metrics.find(name); found != row->metrics.end()) {
        value = found->second;
      }
    }
    values.push_back(value);
  }
  return values;
}

nlohmann::json SaltelliOutput(const std::vector<double>& values, const std::vector<std::string>& factors, int bootstrap,
                              std::uint64_t seed) {
  const std::size_t d = factors.size(), block = d + 2, n = values.size() / block;
  std::vector<double> f_a(n), f_b(n);
  std::vector<std::vector<double>> f_ab(d, std::vector<double>(n));
  for (std::size_t r = 0; r < n; ++r) {
    f_a[r] = values[r * block];
    f_b[r] = values[r * block + 1];
    for (std::size_t i = 0; i < d; ++i) f_ab[i][r] = values[r * block + 2 + i];
  }
  const results::SobolIndices indices = results::EstimateSobolIndices(f_a, f_b, f_ab, bootstrap, seed, kConfidence);
  nlohmann::json output = {{"variance", indices.variance}};
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < d; ++i) {
    list.push_back(
        {{"factor", factors[i]}, {"first_order", ToJson(indices.first_order[i])}, {"total", ToJson(indices.total[i])}});
  }
  output["indices"] = list;
  return output;
}

nlohmann::json MorrisOutput(const std::vector<double>& values, const std::vector<std::string>& factors, int bootstrap,
                            std::uint64_t seed) {
  const std::size_t d = factors.size(), block = d + 1, trajectories = values.size() / block;
  const double delta = kMorrisLevels / (2.0 * (kMorrisLevels - 1));
  std::vector<std::vector<double>> effects(d, std::vector<double>(trajectories));
  for (std::size_t t = 0; t < trajectories; ++t) {
    const MorrisTrajectory trajectory = MorrisTrajectoryOf(seed, static_cast<int>(d), t);
    for (std::size_t s = 1; s <= d; ++s) {
      const auto factor = static_cast<std::size_t>(trajectory.order[s - 1]);
      const int before = trajectory.start_levels[factor];
      const double sign = MorrisMovedLevel(before) > before ? 1.0 : -1.0;
      effects[factor][t] = sign * (values[t * block + s] - values[t * block + s - 1]) / delta;
    }
  }
  const std::vector<results::ElementaryEffectStatistics> statistics =
      results::MorrisStatistics(effects, bootstrap, seed, kConfidence);
  double mean = 0.0, squares = 0.0;
  for (const double value : values) mean += value / static_cast<double>(values.size());
  for (const double value : values) squares += (value - mean) * (value - mean);
  nlohmann::json output = {{"variance", squares / static_cast<double>(values.size() - 1)}};
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < d; ++i) {
    list.push_back({{"factor", factors[i]},
                    {"mu", statistics[i].mu},
                    {"mu_star", ToJson(statistics[i].mu_star)},
                    {"sigma", statistics[i].sigma}});
  }
  output["indices"] = list;
  return output;
}

std::string Ranges(const std::vector<long>& flights) {
  std::string text;
  for (std::size_t i = 0; i < flights.size();) {
    std::size_t j = i;
    while (j + 1 < flights.size() && flights[j + 1] == flights[j] + 1) ++j;
    text += (text.empty() ? "" : ", ") + std::to_string(flights[i]) +
            (j > i ? "-" + std::to_string(flights[j]) : std::string());
    i = j + 1;
  }
  return text;
}

}  // namespace

nlohmann::json AnalyzeSensitivity(const results::FlightTable& table, const nlohmann::json& spec_json, int bootstrap) {
  const std::string design_name = spec_json.contains("design") && spec_json["design"].is_string()
                                      ? spec_json["design"].get<std::string>()
                                      : "random";
  const auto design = ParseEnum<SamplingDesign>(design_name);
  if (design != SamplingDesign::kSaltelli && design != SamplingDesign::kMorris) {
    throw results::InputError("campaign \"" + table.campaign + "\" was flown with design " + design_name +
                              "; sensitivity needs design saltelli (Sobol indices) or morris (elementary effects)");
  }
  const std::vector<std::string> factors = FactorsOf(spec_json);
  const std::size_t block = *design == SamplingDesign::kSaltelli ? factors.size() + 2 : factors.size() + 1;
  nlohmann::json analysis = {{"campaign", table.campaign}, {"seed", table.seed},     {"design", design_name},
                             {"factors", factors},         {"bootstrap", bootstrap}, {"confidence", kConfidence}};
  if (*design == SamplingDesign::kMorris) analysis["morris_levels"] = kMorrisLevels;
  nlohmann::json variants = nlohmann::json::array();
  for (const std::string& variant : table.variants) {
    const std::vector<const results::FlightRow*> flights = FlightsByIndex(table, variant);
    if (flights.empty() || flights.size() % block != 0) {
      throw results::InputError("variant \"" + variant + "\" of campaign \"" + table.campaign + "\" declares " +
                                std::to_string(flights.size()) + " flights, not a whole number of the " + design_name +
                                " design's blocks of " + std::to_string(block) + " (a shard? merge the shards first)");
    }
    std::vector<long> not_flown;
    for (std::size_t k = 0; k < flights.size(); ++k) {
      if (flights[k] == nullptr || !results::IsEvidence(flights[k]->outcome)) not_flown.push_back(static_cast<long>(k));
    }
    nlohmann::json variant_json = {{"name", variant},
                                   {"flights", flights.size()},
                                   {"blocks", flights.size() / block},
                                   {"not_flown", not_flown.size()},
                                   {"not_flown_flights", not_flown}};
    nlohmann::json outputs = nlohmann::json::array();
    std::vector<std::pair<std::string, bool>> columns;
    for (const std::string& metric : table.MetricNames()) columns.emplace_back(metric, false);
    for (const std::string& failure : table.FailureNames()) columns.emplace_back(failure, true);
    for (const auto& [name, failure] : columns) {
      const std::vector<double> values = ColumnValues(flights, name, failure);
      const auto unusable =
          static_cast<long>(std::count_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }));
      nlohmann::json output = {{"name", name},
                               {"kind", failure ? "failure" : "metric"},
                               {"not_computable", unusable - static_cast<long>(not_flown.size())}};
      if (unusable > 0) {
        output["status"] = "unavailable";
        output["reason"] = std::to_string(unusable) + " of " + std::to_string(values.size()) +
                           " flights have no finite value (" + std::to_string(not_flown.size()) +
                           " not flown); every flight of the design is needed";
      } else if (std::all_of(values.begin(), values.end(), [&](double v) { return v == values.front(); })) {
        output["status"] = "constant";
        output["reason"] = "the same value " + results::FormatNumber(values.front()) + " in every flight";
      } else {
        output["status"] = "ok";
        output.update(*design == SamplingDesign::kSaltelli ? SaltelliOutput(values, factors, bootstrap, table.seed)
                                                           : MorrisOutput(values, factors, bootstrap, table.seed));
      }
      outputs.push_back(output);
    }
    variant_json["outputs"] = outputs;
    variants.push_back(variant_json);
  }
  analysis["variants"] = variants;
  return analysis;
}

std::string SensitivityText(const nlohmann::json& analysis) {
  std::ostringstream text;
  const bool saltelli = analysis["design"] == "saltelli";
  text << "campaign " << analysis["campaign"].get<std::string>() << ", design " << analysis["design"].get<std::string>()
       << ", " << analysis["factors"].size() << " dispersions, " << analysis["bootstrap"].get<int>()
       << " bootstrap resamples, " << analysis["confidence"].get<double>() * 100 << " % intervals\n";
  for (const nlohmann::json& variant : analysis["variants"]) {
    text << "\nvariant " << variant["name"].get<std::string>() << ": " << variant["flights"].get<long>()
         << " flights, not flown " << variant["not_flown"].get<long>();
    if (variant["not_flown"].get<long>() > 0) {
      text << " (flights " << Ranges(variant["not_flown_flights"].get<std::vector<long>>()) << ")";
    }
    text << "\n";
    std::vector<const nlohmann::json*> missing;
    for (const nlohmann::json& output : variant["outputs"]) {
      if (output["status"] != "ok") missing.push_back(&output);
    }
    for (const nlohmann::json* output : missing) {
      text << "  " << (*output)["name"].get<std::string>() << ": " << (*output)["status"].get<std::string>() << ": "
           << (*output)["reason"].get<std::string>() << "\n";
    }
    for (const nlohmann::json& output : variant["outputs"]) {
      if (output["status"] != "ok") continue;
      std::vector<nlohmann::json> ranked = output["indices"].get<std::vector<nlohmann::json>>();
      const char* key = saltelli ? "total" : "mu_star";
      std::stable_sort(ranked.begin(), ranked.end(), [&](const nlohmann::json& a, const nlohmann::json& b) {
        return a[key]["value"].get<double>() > b[key]["value"].get<double>();
      });
      text << "  " << output["name"].get<std::string>() << " (variance "
           << results::FormatNumber(output["variance"].get<double>()) << ")\n";
      for (const nlohmann::json& index : ranked) {
        auto interval = [](const nlohmann::json& estimate) {
          return results::FormatNumber(estimate["value"].get<double>()) + " [" +
                 results::FormatNumber(estimate["low"].get<double>()) + ", " +
                 results::FormatNumber(estimate["high"].get<double>()) + "]";
        };
        text << "    " << index["factor"].get<std::string>() << ": ";
        if (saltelli) {
          text << "S1 " << interval(index["first_order"]) << "  ST " << interval(index["total"]) << "\n";
        } else {
          text << "mu* " << interval(index["mu_star"]) << "  mu " << results::FormatNumber(index["mu"].get<double>())
               << "  sigma " << results::FormatNumber(index["sigma"].get<double>()) << "\n";
        }
      }
    }
  }
  return text.str();
}

}  // namespace ridgeline::campaigns
