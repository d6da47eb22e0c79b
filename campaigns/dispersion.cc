#include "campaigns/dispersion.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "world/random_stream.h"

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
    diagnostics->Add(json_path + "/column", path + ": no column \"" + column + "\" in the header \"" + line + "\"");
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
      diagnostics->Add(json_path + "/column",
                       path + ":" + std::to_string(line_number) + ": expected a number in column \"" + column +
                           "\", found \"" + cell + "\"");
      return {};
    }
    values.emplace_back(value);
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
    diagnostics->Add("/dispersions", "expected an object of \"dotted.path\": {\"kind\": ...}, found " + DescribeJson(node));
    return dispersions;
  }
  for (const auto& [dotted, body] : node.items()) {
    const std::string path = "/dispersions/" + dotted;
    const std::size_t problems_before = diagnostics->messages().size();
    nlohmann::json::json_pointer pointer;
    bool pointer_ok = !dotted.empty();
    try {
      if (pointer_ok) pointer = DottedToPointer(dotted);
    } catch (const nlohmann::json::exception&) {
      pointer_ok = false;
    }
    if (!pointer_ok || !scenario_json.contains(pointer)) {
      diagnostics->Add(path, "unknown scenario path (no field /scenario" + (pointer_ok ? pointer.to_string() : dotted) +
                                 "; expected a dotted path such as mission.speed_m_s)");
      continue;
    }
    const nlohmann::json& target = scenario_json[pointer];
    if (!body.is_object()) {
      diagnostics->Add(path, "expected an object {\"kind\": ...}, found " + DescribeJson(body));
      continue;
    }
    if (!body.contains("kind") || !body["kind"].is_string() || !KeysByKind().contains(body["kind"].get<std::string>())) {
      diagnostics->Add(path + "/kind", "expected one of " + KindList() + ", found " +
                                           (body.contains("kind") ? DescribeJson(body["kind"]) : std::string("nothing")));
      continue;
    }
    DispersionSpec dispersion;
    dispersion.path = dotted;
    dispersion.kind = body["kind"].get<std::string>();
    const std::set<std::string>& keys = KeysByKind().at(dispersion.kind);
    for (const auto& [key, unused] : body.items()) {
      if (key != "kind" && !keys.contains(key)) {
        std::string expected = "kind";
        for (const std::string& name : keys) expected += ", " + name;
        diagnostics->Add(path + "/" + key, "unknown field for kind " + dispersion.kind + " (expected one of: " + expected + ")");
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
    const bool numeric_kind = dispersion.kind != "choice";
    if (numeric_kind && !target.is_number()) {
      diagnostics->Add(path, "kind " + dispersion.kind + " needs a numeric scenario field, found " + DescribeJson(target) +
                                 " at /scenario" + pointer.to_string());
      continue;
    }
    const bool integer_target = target.is_number_integer();
    if (integer_target && (dispersion.kind == "uniform" || dispersion.kind == "normal" ||
                           dispersion.kind == "truncated_normal" || dispersion.kind == "log_uniform")) {
      diagnostics->Add(path + "/kind", "expected integer_uniform, choice or csv for the integer field /scenario" +
                                           pointer.to_string() + ", found " + dispersion.kind);
      continue;
    }
    if (dispersion.kind == "uniform" || dispersion.kind == "log_uniform" || dispersion.kind == "integer_uniform" ||
        dispersion.kind == "truncated_normal") {
      number("low", &dispersion.low);
      number("high", &dispersion.high);
      if (diagnostics->messages().size() == problems_before) {
        if (!(dispersion.low <= dispersion.high)) {
          diagnostics->Add(path + "/high", "expected high >= low (" + FormatValue(dispersion.low) + "), found " +
                                               FormatValue(dispersion.high));
        }
        if (dispersion.kind == "log_uniform" && !(dispersion.low > 0.0)) {
          diagnostics->Add(path + "/low", "expected > 0 for log_uniform, found " + FormatValue(dispersion.low));
        }
        if (dispersion.kind == "integer_uniform" &&
            (std::floor(dispersion.low) != dispersion.low || std::floor(dispersion.high) != dispersion.high ||
             std::fabs(dispersion.low) > 1e15 || std::fabs(dispersion.high) > 1e15)) {
          diagnostics->Add(path, "expected integer low and high for integer_uniform");
        }
      }
    }
    if (dispersion.kind == "normal" || dispersion.kind == "truncated_normal") {
      number("mean", &dispersion.mean);
      number("standard_deviation", &dispersion.standard_deviation);
      if (body.contains("standard_deviation") && body["standard_deviation"].is_number() &&
          !(dispersion.standard_deviation >= 0.0)) {
        diagnostics->Add(path + "/standard_deviation", "expected >= 0, found " + DescribeJson(body["standard_deviation"]));
      }
      if (dispersion.kind == "truncated_normal" && diagnostics->messages().size() == problems_before &&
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
    if (dispersion.kind == "choice") {
      if (!body.contains("values") || !body["values"].is_array() || body["values"].empty()) {
        diagnostics->Add(path + "/values", "expected a non-empty array of candidate values, found " +
                                               (body.contains("values") ? DescribeJson(body["values"]) : std::string("nothing")));
        continue;
      }
      for (std::size_t i = 0; i < body["values"].size(); ++i) {
        const nlohmann::json& value = body["values"][i];
        if (!SameKind(value, target) || (integer_target && !value.is_number_integer())) {
          diagnostics->Add(path + "/values/" + std::to_string(i),
                           "expected the type of " + DescribeJson(target) + " at /scenario" + pointer.to_string() +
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
    if (dispersion.kind == "csv") {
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
          diagnostics->Add(path + "/values", "expected a non-empty array of numbers, found " + DescribeJson(body["values"]));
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
            diagnostics->Add(path, "the integer field /scenario" + pointer.to_string() + " needs integer values, found " +
                                       DescribeJson(value));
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
  json["kind"] = dispersion.kind;
  const std::string& kind = dispersion.kind;
  if (kind == "uniform" || kind == "log_uniform" || kind == "truncated_normal") {
    json["low"] = dispersion.low;
    json["high"] = dispersion.high;
  }
  if (kind == "integer_uniform") {
    json["low"] = static_cast<long long>(dispersion.low);
    json["high"] = static_cast<long long>(dispersion.high);
  }
  if (kind == "normal" || kind == "truncated_normal") {
    json["mean"] = dispersion.mean;
    json["standard_deviation"] = dispersion.standard_deviation;
  }
  if (kind == "choice") {
    json["values"] = dispersion.values;
    if (!dispersion.weights.empty()) json["weights"] = dispersion.weights;
  }
  if (kind == "csv") {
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
  const std::string& kind = dispersion.kind;
  if (kind == "uniform") return dispersion.low + (dispersion.high - dispersion.low) * stream.Uniform();
  if (kind == "normal") return dispersion.mean + dispersion.standard_deviation * stream.Normal();
  if (kind == "truncated_normal") {
    if (dispersion.standard_deviation == 0.0) return dispersion.mean;
    for (int attempt = 0; attempt < 1'000'000; ++attempt) {
      const double value = dispersion.mean + dispersion.standard_deviation * stream.Normal();
      if (value >= dispersion.low && value <= dispersion.high) return value;
    }
    throw std::runtime_error("dispersion " + dispersion.path + ": no truncated-normal value in 10^6 draws");
  }
  if (kind == "log_uniform") {
    const double log_low = std::log(dispersion.low), log_high = std::log(dispersion.high);
    return std::exp(log_low + (log_high - log_low) * stream.Uniform());
  }
  if (kind == "integer_uniform") {
    const auto low = static_cast<long long>(dispersion.low);
    const auto count = static_cast<std::uint64_t>(static_cast<long long>(dispersion.high) - low) + 1;
    return low + static_cast<long long>(stream.NextU64() % count);
  }
  if (kind == "choice") {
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
  if (kind == "csv") {
    const std::size_t rows = dispersion.values.size();
    const std::size_t row = dispersion.pick == "random" ? static_cast<std::size_t>(stream.NextU64() % rows)
                                                        : static_cast<std::size_t>(flight_index % rows);
    return dispersion.values[row];
  }
  throw std::logic_error("unknown dispersion kind " + kind);
}

}  // namespace ridgeline::campaigns
