#include "campaigns/dispersion.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "campaigns/campaign_limits.h"
#include "campaigns/spec_json.h"
#include "core/random_stream.h"
#include "results/json_input.h"
#include "results/number_format.h"

namespace ridgeline::campaigns {
namespace {

const std::map<std::string, std::set<std::string>>& KeysByKind() {
  static const std::map<std::string, std::set<std::string>> kKeys = {
      {"uniform", {"low", "high"}},
      {"normal", {"mean", "standard_deviation"}},
      {"truncated_normal", {"mean", "standard_deviation", "low", "high"}},
      {"log_uniform", {"low", "high"}},
      {"integer_uniform", {"low", "high"}},
      {"choice", {"values", "weights"}},
      {"csv", {"file", "column", "pick", "values"}},
  };
  return kKeys;
}

std::string KindList() {
  std::string list;
  for (const auto& [kind, unused] : KeysByKind()) list += (list.empty() ? "" : ", ") + kind;
  return list;
}

bool SameKind(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) return true;
  return a.type() == b.type();
}

/// Reads the numeric CSV column `column` of `path`; problems to `diagnostics` at `json_path`.
std::vector<nlohmann::json> ReadCsvColumn(const std::string& path, const std::string& column,
                                          const std::string& json_path, SpecDiagnostics* diagnostics) {
  std::ifstream file(path);
  if (!file) {
    diagnostics->Add(json_path + "/file", "cannot open CSV file " + path);
    return {};
  }
  std::error_code size_error;
  const auto bytes = std::filesystem::file_size(path, size_error);
  if (!size_error && bytes > static_cast<std::uintmax_t>(limits::kMaxDispersionCsvBytes)) {
    diagnostics->Add(json_path + "/file", path + ": size " + std::to_string(bytes) + " bytes; the limit is " +
                                              std::to_string(limits::kMaxDispersionCsvBytes) +
                                              " (limits::kMaxDispersionCsvBytes, docs/campaign-spec.md#limits)");
    return {};
  }
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream stream(line);
    while (std::getline(stream, cell, ',')) {
      while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
      while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
      cells.push_back(cell);
    }
    return cells;
  };
  std::string line;
  if (!std::getline(file, line)) {
    diagnostics->Add(json_path + "/file", path + ": empty CSV file (expected a header row)");
    return {};
  }
  const std::vector<std::string> header = split(line);
  std::size_t index = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == column) index = i;
  }
  if (index == header.size()) {
    diagnostics->Add(json_path + "/column", path + ": no column \"" + column + "\" in the header \"" +
                                                results::ShortenForMessage(line) + "\"");
    return {};
  }
  std::vector<nlohmann::json> values;
  int line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
    double value = 0.0;
    const std::string cell = index < cells.size() ? cells[index] : "";
    const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
    if (cell.empty() || result.ec != std::errc() || result.ptr != cell.data() + cell.size() || !std::isfinite(value)) {
      diagnostics->Add(json_path + "/column", path + ":" + std::to_string(line_number) +
                                                  ": expected a number in column \"" + column + "\", found \"" +
                                                  results::ShortenForMessage(cell) + "\"");
      return {};
    }
    values.emplace_back(value);
    if (static_cast<long long>(values.size()) > limits::kMaxDispersionValues) {
      diagnostics->Add(json_path + "/file", path + ": more than " + std::to_string(limits::kMaxDispersionValues) +
                                                " rows; the limit is " + std::to_string(limits::kMaxDispersionValues) +
                                                " (limits::kMaxDispersionValues, docs/campaign-spec.md#limits)");
      return {};
    }
  }
  if (values.empty()) diagnostics->Add(json_path + "/file", path + ": column \"" + column + "\" has no rows");
  return values;
}

}  // namespace

std::string DispersionStreamName(const std::string& path) { return "dispersion." + path; }

nlohmann::json::json_pointer DottedToPointer(const std::string& dotted) {
  std::string pointer;
  std::stringstream stream(dotted);
  std::string part;
  while (std::getline(stream, part, '.')) pointer += "/" + part;
  return nlohmann::json::json_pointer(pointer);
}

std::vector<DispersionSpec> ParseDispersions(const nlohmann::json& node, const nlohmann::json& scenario_json,
                                             const std::string& base_directory, SpecDiagnostics* diagnostics) {
  std::vector<DispersionSpec> dispersions;
  if (!node.is_object()) {
    diagnostics->Add("/dispersions",
                     "expected an object of \"dotted.path\": {\"kind\": ...}, found " + DescribeJson(node));
    return dispersions;
  }
  for (const auto& item : node.items()) {
    // Named references, not a structured binding: the lambdas below capture
    // them, which clang 14 does not allow for bindings (C++20 P1091R3).
    const std::string& dotted = item.key();
    const nlohmann::json& body = item.value();
    const std::string path = "/dispersions/" + dotted;
    const std::size_t problems_before = diagnostics->messages().size();
    nlohmann::json::json_pointer pointer;
    bool pointer_ok = !dotted.empty();
    try {
      if (pointer_ok) pointer = DottedToPointer(dotted);
    } catch (const nlohmann::json::exception&) {
      pointer_ok = false;
    }
    if (!pointer_ok || !ContainsPath(scenario_json, pointer)) {
      diagnostics->Add(path, "unknown scenario path (no field /scenario" + (pointer_ok ? pointer.to_string() : dotted) +
                                 "; expected a dotted path such as mission.speed_m_s)");
      continue;
    }
    const nlohmann::json& target = scenario_json[pointer];
    if (!body.is_object()) {
      diagnostics->Add(path, "expected an object {\"kind\": ...}, found " + DescribeJson(body));
      continue;
    }
    if (!body.contains("kind") || !body["kind"].is_string() ||
        !KeysByKind().contains(body["kind"].get<std::string>())) {
      diagnostics->Add(path + "/kind",
                       "expected one of " + KindList() + ", found " +
                           (body.contains("kind") ? DescribeJson(body["kind"]) : std::string("nothing")));
      continue;
    }
    DispersionSpec dispersion;
    dispersion.path = dotted;
    const std::string kind_name = body["kind"].get<std::string>();
    dispersion.kind = *ParseEnum<DispersionKind>(kind_name);
    const std::set<std::string>& keys = KeysByKind().at(kind_name);
    for (const auto& [key, unused] : body.items()) {
      if (key != "kind" && !keys.contains(key)) {
        std::string expected = "kind";
        for (const std::string& name : keys) expected += ", " + name;
        diagnostics->Add(path + "/" + key,
                         "unknown field for kind " + kind_name + " (expected one of: " + expected + ")");
      }
    }
    auto number = [&](const char* key, double* value) {
      if (!body.contains(key)) {
        diagnostics->Add(path + "/" + key, "missing required field");
      } else {
        ReadJson(body[key], path + "/" + key, diagnostics, *value);
        if (!std::isfinite(*value)) diagnostics->Add(path + "/" + key, "expected a finite number");
      }
    };
    const bool numeric_kind = dispersion.kind != DispersionKind::kChoice;
    if (numeric_kind && !target.is_number()) {
      diagnostics->Add(path, "kind " + kind_name + " needs a numeric scenario field, found " + DescribeJson(target) +
                                 " at /scenario" + pointer.to_string());
      continue;
    }
    const bool integer_target = target.is_number_integer();
    if (integer_target &&
        (dispersion.kind == DispersionKind::kUniform || dispersion.kind == DispersionKind::kNormal ||
         dispersion.kind == DispersionKind::kTruncatedNormal || dispersion.kind == DispersionKind::kLogUniform)) {
      diagnostics->Add(path + "/kind", "expected integer_uniform, choice or csv for the integer field /scenario" +
                                           pointer.to_string() + ", found " + kind_name);
      continue;
    }
    if (dispersion.kind == DispersionKind::kUniform || dispersion.kind == DispersionKind::kLogUniform ||
        dispersion.kind == DispersionKind::kIntegerUniform || dispersion.kind == DispersionKind::kTruncatedNormal) {
      number("low", &dispersion.low);
      number("high", &dispersion.high);
      if (diagnostics->messages().size() == problems_before) {
        if (!(dispersion.low <= dispersion.high)) {
          diagnostics->Add(path + "/high", "expected high >= low (" + FormatValue(dispersion.low) + "), found " +
                                               FormatValue(dispersion.high));
        }
        if (dispersion.kind == DispersionKind::kLogUniform && !(dispersion.low > 0.0)) {
          diagnostics->Add(path + "/low", "expected > 0 for log_uniform, found " + FormatValue(dispersion.low));
        }
        if (dispersion.kind == DispersionKind::kIntegerUniform &&
            (std::floor(dispersion.low) != dispersion.low || std::floor(dispersion.high) != dispersion.high ||
             std::fabs(dispersion.low) > 1e15 || std::fabs(dispersion.high) > 1e15)) {
          diagnostics->Add(path, "expected integer low and high for integer_uniform");
        }
      }
    }
    if (dispersion.kind == DispersionKind::kNormal || dispersion.kind == DispersionKind::kTruncatedNormal) {
      number("mean", &dispersion.mean);
      number("standard_deviation", &dispersion.standard_deviation);
      if (body.contains("standard_deviation") && body["standard_deviation"].is_number() &&
          !(dispersion.standard_deviation >= 0.0)) {
        diagnostics->Add(path + "/standard_deviation",
                         "expected >= 0, found " + DescribeJson(body["standard_deviation"]));
      }
      if (dispersion.kind == DispersionKind::kTruncatedNormal && diagnostics->messages().size() == problems_before &&
          dispersion.standard_deviation > 0.0) {
        const double z_low = (dispersion.low - dispersion.mean) / dispersion.standard_deviation;
        const double z_high = (dispersion.high - dispersion.mean) / dispersion.standard_deviation;
        const double mass = 0.5 * (std::erfc(-z_high / std::sqrt(2.0)) - std::erfc(-z_low / std::sqrt(2.0)));
        if (!(mass >= 1e-4)) {
          diagnostics->Add(path, "the interval [low, high] holds " + FormatValue(mass) +
                                     " of the normal's probability (expected >= 1e-4)");
        }
      }
    }
    if (dispersion.kind == DispersionKind::kChoice) {
      if (!body.contains("values") || !body["values"].is_array() || body["values"].empty()) {
        diagnostics->Add(path + "/values",
                         "expected a non-empty array of candidate values, found " +
                             (body.contains("values") ? DescribeJson(body["values"]) : std::string("nothing")));
        continue;
      }
      if (static_cast<long long>(body["values"].size()) > limits::kMaxDispersionValues) {
        diagnostics->Add(path + "/values", std::to_string(body["values"].size()) + " values; the limit is " +
                                               std::to_string(limits::kMaxDispersionValues) +
                                               " (limits::kMaxDispersionValues, docs/campaign-spec.md#limits)");
        continue;
      }
      for (std::size_t i = 0; i < body["values"].size(); ++i) {
        const nlohmann::json& value = body["values"][i];
        if (!SameKind(value, target) || (integer_target && !value.is_number_integer())) {
          diagnostics->Add(path + "/values/" + std::to_string(i), "expected the type of " + DescribeJson(target) +
                                                                      " at /scenario" + pointer.to_string() +
                                                                      ", found " + DescribeJson(value));
        }
        dispersion.values.push_back(value);
      }
      if (body.contains("weights")) {
        ReadJson(body["weights"], path + "/weights", diagnostics, dispersion.weights);
        double total = 0.0;
        for (const double weight : dispersion.weights) {
          if (!(weight >= 0.0) || !std::isfinite(weight)) diagnostics->Add(path + "/weights", "expected weights >= 0");
          total += weight;
        }
        if (dispersion.weights.size() != dispersion.values.size()) {
          diagnostics->Add(path + "/weights", "expected " + std::to_string(dispersion.values.size()) +
                                                  " weights (one per value), found " +
                                                  std::to_string(dispersion.weights.size()));
        } else if (!(total > 0.0)) {
          diagnostics->Add(path + "/weights", "expected a positive total weight");
        }
      }
    }
    if (dispersion.kind == DispersionKind::kCsv) {
      if (!body.contains("column")) {
        diagnostics->Add(path + "/column", "missing required field");
      } else {
        ReadJson(body["column"], path + "/column", diagnostics, dispersion.column);
      }
      if (body.contains("pick")) {
        ReadJson(body["pick"], path + "/pick", diagnostics, dispersion.pick);
        if (dispersion.pick != "flight" && dispersion.pick != "random") {
          diagnostics->Add(path + "/pick", "expected \"flight\" or \"random\", found " + DescribeJson(body["pick"]));
        }
      }
      if (body.contains("file")) ReadJson(body["file"], path + "/file", diagnostics, dispersion.file);
      if (body.contains("values")) {
        // Resolved form (a manifest): rows inlined.
        if (!body["values"].is_array() || body["values"].empty()) {
          diagnostics->Add(path + "/values",
                           "expected a non-empty array of numbers, found " + DescribeJson(body["values"]));
        } else {
          for (const nlohmann::json& value : body["values"]) dispersion.values.push_back(value);
        }
      } else if (!body.contains("file")) {
        diagnostics->Add(path + "/file", "missing required field");
      } else if (diagnostics->messages().size() == problems_before) {
        std::filesystem::path file(dispersion.file);
        if (file.is_relative()) file = std::filesystem::path(base_directory) / file;
        dispersion.values = ReadCsvColumn(file.string(), dispersion.column, path, diagnostics);
      }
      if (integer_target) {
        for (const nlohmann::json& value : dispersion.values) {
          const double number_value = value.get<double>();
          if (std::floor(number_value) != number_value) {
            diagnostics->Add(path, "the integer field /scenario" + pointer.to_string() +
                                       " needs integer values, found " + DescribeJson(value));
            break;
          }
        }
        for (nlohmann::json& value : dispersion.values) value = static_cast<long long>(value.get<double>());
      }
    }
    if (diagnostics->messages().size() == problems_before) dispersions.push_back(std::move(dispersion));
  }
  return dispersions;
}

nlohmann::json DispersionToJson(const DispersionSpec& dispersion) {
  nlohmann::json json;
  json["kind"] = EnumName(dispersion.kind);
  const DispersionKind kind = dispersion.kind;
  if (kind == DispersionKind::kUniform || kind == DispersionKind::kLogUniform ||
      kind == DispersionKind::kTruncatedNormal) {
    json["low"] = dispersion.low;
    json["high"] = dispersion.high;
  }
  if (kind == DispersionKind::kIntegerUniform) {
    json["low"] = static_cast<long long>(dispersion.low);
    json["high"] = static_cast<long long>(dispersion.high);
  }
  if (kind == DispersionKind::kNormal || kind == DispersionKind::kTruncatedNormal) {
    json["mean"] = dispersion.mean;
    json["standard_deviation"] = dispersion.standard_deviation;
  }
  if (kind == DispersionKind::kChoice) {
    json["values"] = dispersion.values;
    if (!dispersion.weights.empty()) json["weights"] = dispersion.weights;
  }
  if (kind == DispersionKind::kCsv) {
    if (!dispersion.file.empty()) json["file"] = dispersion.file;
    json["column"] = dispersion.column;
    json["pick"] = dispersion.pick;
    json["values"] = dispersion.values;
  }
  return json;
}

nlohmann::json DrawDispersion(const DispersionSpec& dispersion, std::uint64_t campaign_seed,
                              std::uint64_t flight_index) {
  RandomStream stream(campaign_seed, flight_index, DispersionStreamName(dispersion.path));
  const DispersionKind kind = dispersion.kind;
  if (kind == DispersionKind::kUniform) return dispersion.low + (dispersion.high - dispersion.low) * stream.Uniform();
  if (kind == DispersionKind::kNormal) return dispersion.mean + dispersion.standard_deviation * stream.Normal();
  if (kind == DispersionKind::kTruncatedNormal) {
    if (dispersion.standard_deviation == 0.0) return dispersion.mean;
    for (int attempt = 0; attempt < 1'000'000; ++attempt) {
      const double value = dispersion.mean + dispersion.standard_deviation * stream.Normal();
      if (value >= dispersion.low && value <= dispersion.high) return value;
    }
    throw std::runtime_error("dispersion " + dispersion.path + ": no truncated-normal value in 10^6 draws");
  }
  if (kind == DispersionKind::kLogUniform) {
    const double log_low = std::log(dispersion.low), log_high = std::log(dispersion.high);
    return std::exp(log_low + (log_high - log_low) * stream.Uniform());
  }
  if (kind == DispersionKind::kIntegerUniform) {
    const auto low = static_cast<long long>(dispersion.low);
    const auto count = static_cast<std::uint64_t>(static_cast<long long>(dispersion.high) - low) + 1;
    return low + static_cast<long long>(stream.NextU64() % count);
  }
  if (kind == DispersionKind::kChoice) {
    if (dispersion.weights.empty()) {
      return dispersion.values[static_cast<std::size_t>(stream.NextU64() % dispersion.values.size())];
    }
    double total = 0.0;
    for (const double weight : dispersion.weights) total += weight;
    const double target = stream.Uniform() * total;
    double cumulative = 0.0;
    for (std::size_t i = 0; i < dispersion.values.size(); ++i) {
      cumulative += dispersion.weights[i];
      if (target < cumulative) return dispersion.values[i];
    }
    for (std::size_t i = dispersion.values.size(); i-- > 0;) {
      if (dispersion.weights[i] > 0.0) return dispersion.values[i];
    }
  }
  if (kind == DispersionKind::kCsv) {
    const std::size_t rows = dispersion.values.size();
    const std::size_t row = dispersion.pick == "random" ? static_cast<std::size_t>(stream.NextU64() % rows)
                                                        : static_cast<std::size_t>(flight_index % rows);
    return dispersion.values[row];
  }
  throw std::logic_error("unknown dispersion kind " + std::string(EnumName(kind)));
}

double InverseNormalCdf(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  constexpr double kLow = 0.02425;
  double x = 0.0;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - kLow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

nlohmann::json DispersionQuantile(const DispersionSpec& dispersion, double u, double z, std::uint64_t flight_index) {
  const DispersionKind kind = dispersion.kind;
  if (kind == DispersionKind::kUniform) return dispersion.low + (dispersion.high - dispersion.low) * u;
  if (kind == DispersionKind::kNormal) return dispersion.mean + dispersion.standard_deviation * z;
  if (kind == DispersionKind::kTruncatedNormal) {
    if (dispersion.standard_deviation == 0.0) return dispersion.mean;
    auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    const double p_low = phi((dispersion.low - dispersion.mean) / dispersion.standard_deviation);
    const double p_high = phi((dispersion.high - dispersion.mean) / dispersion.standard_deviation);
    const double value =
        dispersion.mean + dispersion.standard_deviation * InverseNormalCdf(p_low + u * (p_high - p_low));
    return std::clamp(value, dispersion.low, dispersion.high);
  }
  if (kind == DispersionKind::kLogUniform) {
    const double log_low = std::log(dispersion.low), log_high = std::log(dispersion.high);
    return std::exp(log_low + (log_high - log_low) * u);
  }
  if (kind == DispersionKind::kIntegerUniform) {
    const auto low = static_cast<long long>(dispersion.low);
    const auto count = static_cast<long long>(dispersion.high) - low + 1;
    return low + std::min(count - 1, static_cast<long long>(std::floor(u * static_cast<double>(count))));
  }
  if (kind == DispersionKind::kChoice) {
    std::vector<double> weights = dispersion.weights;
    if (weights.empty()) weights.assign(dispersion.values.size(), 1.0);
    double total = 0.0;
    for (const double weight : weights) total += weight;
    double cumulative = 0.0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      cumulative += weights[i];
      if (u * total < cumulative) return dispersion.values[i];
    }
    for (std::size_t i = weights.size(); i-- > 0;) {
      if (weights[i] > 0.0) return dispersion.values[i];
    }
  }
  if (kind == DispersionKind::kCsv) {
    const std::size_t rows = dispersion.values.size();
    if (dispersion.pick != "random") return dispersion.values[static_cast<std::size_t>(flight_index % rows)];
    return dispersion.values[std::min(rows - 1, static_cast<std::size_t>(std::floor(u * static_cast<double>(rows))))];
  }
  throw std::logic_error("unknown dispersion kind " + std::string(EnumName(kind)));
}

std::vector<CorrelationGroup> ParseCorrelations(const nlohmann::json& node,
                                                const std::vector<DispersionSpec>& dispersions,
                                                SpecDiagnostics* diagnostics) {
  std::vector<CorrelationGroup> groups;
  if (!node.is_array()) {
    diagnostics->Add("/correlations",
                     "expected an array of {\"paths\": [...], \"matrix\": [[...]]}, found " + DescribeJson(node));
    return groups;
  }
  std::set<std::string> used;
  for (std::size_t g = 0; g < node.size(); ++g) {
    const std::string path = "/correlations/" + std::to_string(g);
    const nlohmann::json& item = node[g];
    const std::size_t problems_before = diagnostics->messages().size();
    if (!item.is_object()) {
      diagnostics->Add(path, "expected an object {\"paths\": [...], \"matrix\": [[...]]}, found " + DescribeJson(item));
      continue;
    }
    for (const auto& [key, unused] : item.items()) {
      if (key != "paths" && key != "matrix")
        diagnostics->Add(path + "/" + key, "unknown field (expected one of: matrix, paths)");
    }
    CorrelationGroup group;
    if (!item.contains("paths")) {
      diagnostics->Add(path + "/paths", "missing required field");
      continue;
    }
    ReadJson(item["paths"], path + "/paths", diagnostics, group.paths);
    if (diagnostics->messages().size() != problems_before) continue;
    if (group.paths.size() < 2) diagnostics->Add(path + "/paths", "expected at least two dispersion paths");
    for (std::size_t i = 0; i < group.paths.size(); ++i) {
      const std::string member_path = path + "/paths/" + std::to_string(i);
      const auto found = std::find_if(dispersions.begin(), dispersions.end(),
                                      [&](const DispersionSpec& d) { return d.path == group.paths[i]; });
      if (found == dispersions.end()) {
        diagnostics->Add(member_path, "expected the path of a dispersion, found \"" + group.paths[i] + "\"");
      } else if (found->kind == DispersionKind::kCsv && found->pick != "random") {
        diagnostics->Add(member_path, "a csv dispersion with pick \"flight\" is not random and cannot be correlated");
      }
      if (!used.insert(group.paths[i]).second)
        diagnostics->Add(member_path, "\"" + group.paths[i] + "\" is already in a correlation group");
    }
    if (!item.contains("matrix")) {
      diagnostics->Add(path + "/matrix", "missing required field");
      continue;
    }
    ReadJson(item["matrix"], path + "/matrix", diagnostics, group.correlation);
    if (diagnostics->messages().size() != problems_before) continue;
    const std::size_t n = group.paths.size();
    bool shape_ok = group.correlation.size() == n;
    for (const auto& row : group.correlation) shape_ok = shape_ok && row.size() == n;
    if (!shape_ok) {
      diagnostics->Add(path + "/matrix",
                       "expected a " + std::to_string(n) + " x " + std::to_string(n) + " matrix (one row per path)");
      continue;
    }
    Eigen::MatrixXd matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const double value = group.correlation[i][j];
        matrix(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = value;
        if (i == j && value != 1.0) {
          diagnostics->Add(path + "/matrix/" + std::to_string(i) + "/" + std::to_string(j),
                           "expected 1 on the diagonal, found " + FormatValue(value));
        }
        if (value != group.correlation[j][i] || !(std::fabs(value) <= 1.0)) {
          diagnostics->Add(path + "/matrix/" + std::to_string(i) + "/" + std::to_string(j),
                           "expected a symmetric matrix of correlations in [-1, 1], found " + FormatValue(value));
        }
      }
    }
    if (diagnostics->messages().size() != problems_before) continue;
    const Eigen::LLT<Eigen::MatrixXd> llt(matrix);
    if (llt.info() != Eigen::Success) {
      diagnostics->Add(path + "/matrix", "expected a positive-definite correlation matrix");
      continue;
    }
    const Eigen::MatrixXd lower = llt.matrixL();
    group.cholesky.assign(n, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j <= i; ++j)
        group.cholesky[i][j] = lower(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
    groups.push_back(std::move(group));
  }
  return groups;
}

nlohmann::json CorrelationToJson(const CorrelationGroup& group) {
  return {{"paths", group.paths}, {"matrix", group.correlation}};
}

nlohmann::json DrawAllDispersions(const std::vector<DispersionSpec>& dispersions,
                                  const std::vector<CorrelationGroup>& correlations, std::uint64_t campaign_seed,
                                  std::uint64_t flight_index) {
  nlohmann::json parameters = nlohmann::json::object();
  std::set<std::string> grouped;
  for (const CorrelationGroup& group : correlations) {
    std::string name = "correlation.";
    for (std::size_t i = 0; i < group.paths.size(); ++i) name += (i ? "+" : "") + group.paths[i];
    RandomStream stream(campaign_seed, flight_index, name);
    const std::size_t n = group.paths.size();
    std::vector<double> z(n);
    for (double& value : z) value = stream.Normal();
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0.0;
      for (std::size_t j = 0; j <= i; ++j) x += group.cholesky[i][j] * z[j];
      const double u = 0.5 * std::erfc(-x / std::sqrt(2.0));
      const auto member = std::find_if(dispersions.begin(), dispersions.end(),
                                       [&](const DispersionSpec& d) { return d.path == group.paths[i]; });
      parameters[group.paths[i]] = DispersionQuantile(*member, u, x, flight_index);
      grouped.insert(group.paths[i]);
    }
  }
  for (const DispersionSpec& dispersion : dispersions) {
    if (!grouped.contains(dispersion.path)) {
      parameters[dispersion.path] = DrawDispersion(dispersion, campaign_seed, flight_index);
    }
  }
  return parameters;
}

std::vector<std::string> DesignFactors(const std::vector<DispersionSpec>& dispersions) {
  std::vector<std::string> factors;
  for (const DispersionSpec& dispersion : dispersions) {
    if (dispersion.kind != DispersionKind::kCsv || dispersion.pick == "random") factors.push_back(dispersion.path);
  }
  return factors;
}

nlohmann::json DispersionsAtCoordinates(const std::vector<DispersionSpec>& dispersions,
                                        const std::vector<CorrelationGroup>& correlations, const std::vector<double>& u,
                                        std::uint64_t flight_index) {
  const std::vector<std::string> factors = DesignFactors(dispersions);
  if (u.size() != factors.size()) throw std::logic_error("DispersionsAtCoordinates: one coordinate per factor");
  std::map<std::string, double> u_by_path;
  for (std::size_t i = 0; i < factors.size(); ++i) u_by_path[factors[i]] = u[i];
  auto find = [&](const std::string& path) {
    return std::find_if(dispersions.begin(), dispersions.end(),
                        [&](const DispersionSpec& d) { return d.path == path; });
  };
  nlohmann::json parameters = nlohmann::json::object();
  std::set<std::string> grouped;
  for (const CorrelationGroup& group : correlations) {
    const std::size_t n = group.paths.size();
    std::vector<double> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = InverseNormalCdf(u_by_path.at(group.paths[i]));
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0.0;
      for (std::size_t j = 0; j <= i; ++j) x += group.cholesky[i][j] * z[j];
      parameters[group.paths[i]] =
          DispersionQuantile(*find(group.paths[i]), 0.5 * std::erfc(-x / std::sqrt(2.0)), x, flight_index);
      grouped.insert(group.paths[i]);
    }
  }
  for (const DispersionSpec& dispersion : dispersions) {
    if (grouped.contains(dispersion.path)) continue;
    const auto found = u_by_path.find(dispersion.path);
    const double p = found == u_by_path.end() ? 0.5 : found->second;
    parameters[dispersion.path] = DispersionQuantile(dispersion, p, InverseNormalCdf(p), flight_index);
  }
  return parameters;
}

}  // namespace ridgeline::campaigns

namespace ridgeline::campaigns {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalLogPdf(double x, double mean, double sd) {
  const double t = (x - mean) / sd;
  return -0.5 * t * t - std::log(sd) - 0.5 * std::log(2.0 * std::numbers::pi);
}

bool IsDiscrete(const DispersionSpec& dispersion) {
  return dispersion.kind == DispersionKind::kIntegerUniform || dispersion.kind == DispersionKind::kChoice ||
         dispersion.kind == DispersionKind::kCsv;
}

/// Marginal log density (or log pmf) of `value`; -inf outside the support, NaN for a non-number.
double MarginalLogDensity(const DispersionSpec& d, const nlohmann::json& value) {
  if (d.kind == DispersionKind::kChoice || d.kind == DispersionKind::kCsv) {
    if (d.kind == DispersionKind::kCsv && d.pick != "random") {
      return std::ranges::find(d.values, value) != d.values.end() ? 0.0 : kMinusInf;
    }
    double matching = 0.0;
    double total = 0.0;
    for (std::size_t i = 0; i < d.values.size(); ++i) {
      const double weight = d.kind == DispersionKind::kChoice && !d.weights.empty() ? d.weights[i] : 1.0;
      total += weight;
      if (d.values[i] == value) matching += weight;
    }
    return matching > 0.0 ? std::log(matching / total) : kMinusInf;
  }
  if (!value.is_number()) return kNaN;
  const double x = value.get<double>();
  if (!std::isfinite(x)) return kMinusInf;
  switch (d.kind) {
    case DispersionKind::kUniform:
      return x >= d.low && x <= d.high ? -std::log(d.high - d.low) : kMinusInf;
    case DispersionKind::kNormal:
      return NormalLogPdf(x, d.mean, d.standard_deviation);
    case DispersionKind::kTruncatedNormal: {
      if (x < d.low || x > d.high) return kMinusInf;
      if (d.standard_deviation == 0.0) return x == d.mean ? 0.0 : kMinusInf;
      const double mass =
          NormalCdf((d.high - d.mean) / d.standard_deviation) - NormalCdf((d.low - d.mean) / d.standard_deviation);
      return NormalLogPdf(x, d.mean, d.standard_deviation) - std::log(mass);
    }
    case DispersionKind::kLogUniform:
      return x >= d.low && x <= d.high ? -std::log(x) - std::log(std::log(d.high / d.low)) : kMinusInf;
    case DispersionKind::kIntegerUniform:
      return x >= d.low && x <= d.high && x == std::floor(x) ? -std::log1p(d.high - d.low) : kMinusInf;
    default:
      return kNaN;
  }
}

/// Normal score z = Phi^-1(F(x)) of a continuous member's value `x` (inside its support).
double NormalScore(const DispersionSpec& d, double x) {
  switch (d.kind) {
    case DispersionKind::kNormal:
      return (x - d.mean) / d.standard_deviation;
    case DispersionKind::kUniform:
      return InverseNormalCdf((x - d.low) / (d.high - d.low));
    case DispersionKind::kTruncatedNormal: {
      const double p_low = NormalCdf((d.low - d.mean) / d.standard_deviation);
      const double p_high = NormalCdf((d.high - d.mean) / d.standard_deviation);
      return InverseNormalCdf((NormalCdf((x - d.mean) / d.standard_deviation) - p_low) / (p_high - p_low));
    }
    case DispersionKind::kLogUniform:
      return InverseNormalCdf((std::log(x) - std::log(d.low)) / (std::log(d.high) - std::log(d.low)));
    default:
      return kNaN;
  }
}

}  // namespace

std::string DispersionSupportProblem(const DispersionSpec& d, const nlohmann::json& value) {
  auto interval = [&](const char* what) {
    return std::string("expected ") + what + " in [" + results::FormatNumber(d.low, 10) + ", " +
           results::FormatNumber(d.high, 10) + "] (" + std::string(EnumName(d.kind)) + ")";
  };
  switch (d.kind) {
    case DispersionKind::kChoice:
    case DispersionKind::kCsv: {
      if (std::ranges::find(d.values, value) != d.values.end()) return "";
      std::string list;
      for (const nlohmann::json& candidate : d.values) list += (list.empty() ? "" : ", ") + candidate.dump();
      return "expected one of " + list + " (" + std::string(EnumName(d.kind)) + ")";
    }
    case DispersionKind::kNormal:
      return value.is_number() && std::isfinite(value.get<double>()) ? "" : "expected a finite number (normal)";
    case DispersionKind::kIntegerUniform:
      return value.is_number() && std::isfinite(value.get<double>()) &&
                     value.get<double>() == std::floor(value.get<double>()) && value.get<double>() >= d.low &&
                     value.get<double>() <= d.high
                 ? ""
                 : interval("an integer");
    default:
      return value.is_number() && value.get<double>() >= d.low && value.get<double>() <= d.high ? ""
                                                                                                : interval("a number");
  }
}

double DispersionLogDensity(const std::vector<DispersionSpec>& dispersions,
                            const std::vector<CorrelationGroup>& correlations, const nlohmann::json& parameters) {
  double total = 0.0;
  for (const DispersionSpec& dispersion : dispersions) {
    if (!parameters.contains(dispersion.path)) return kNaN;
    total += MarginalLogDensity(dispersion, parameters[dispersion.path]);
  }
  if (std::isnan(total) || total == kMinusInf) return total;
  for (const CorrelationGroup& group : correlations) {
    const auto n = static_cast<Eigen::Index>(group.paths.size());
    Eigen::VectorXd z(n);
    Eigen::MatrixXd correlation(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto member = std::ranges::find_if(
          dispersions, [&](const DispersionSpec& d) { return d.path == group.paths[static_cast<std::size_t>(i)]; });
      if (member == dispersions.end() || IsDiscrete(*member) ||
          (member->kind == DispersionKind::kTruncatedNormal && member->standard_deviation == 0.0)) {
        return kNaN;
      }
      z[i] = NormalScore(*member, parameters[member->path].get<double>());
      for (Eigen::Index j = 0; j < n; ++j) {
        correlation(i, j) = group.correlation[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      }
    }
    if (!z.allFinite()) return kNaN;  // a value at a bound of its support: u is 0 or 1, where c(u) has no value
    const Eigen::LLT<Eigen::MatrixXd> llt(correlation);
    const Eigen::VectorXd w = llt.matrixL().solve(z);
    const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    total += -0.5 * (w.squaredNorm() - z.squaredNorm()) - 0.5 * log_det;
  }
  return total;
}

}  // namespace ridgeline::campaigns
