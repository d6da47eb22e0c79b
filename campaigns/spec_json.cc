#include "campaigns/spec_json.h"

#include "results/json_input.h"

#include <cmath>
#include <limits>

namespace ridgeline::campaigns {

void SpecDiagnostics::Add(const std::string& path, const std::string& message) {
  messages_.push_back(file_ + ": " + (path.empty() ? std::string("/") : path) + ": " + message);
}

void SpecDiagnostics::AddAll(const std::string& prefix, const FieldErrors& errors) {
  for (const FieldError& error : errors) Add(prefix + "/" + error.path, error.message);
}

namespace {
std::string Join(const std::vector<std::string>& lines) {
  std::string joined;
  for (const std::string& line : lines) {
    if (!joined.empty()) joined += '\n';
    joined += line;
  }
  return joined;
}
}  // namespace

SpecError::SpecError(const std::vector<std::string>& messages)
    : std::runtime_error(Join(messages)), messages_(messages) {}

void ThrowIfAny(const SpecDiagnostics& diagnostics) {
  if (!diagnostics.empty()) throw SpecError(diagnostics.messages());
}

bool ContainsPath(const nlohmann::json& document, const nlohmann::json::json_pointer& pointer) {
  try {
    return document.contains(pointer);
  } catch (const nlohmann::json::exception&) {
    return false;  // e.g. out_of_range.404 for an empty array index token
  }
}

std::string DescribeJson(const nlohmann::json& value) {
  const std::string text = results::EchoJson(value, 40);
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return "boolean " + text;
    case nlohmann::json::value_t::string:
      return "string " + text;
    case nlohmann::json::value_t::array:
      return "array " + text;
    case nlohmann::json::value_t::object:
      return "object " + text;
    default:
      return "number " + text;
  }
}

void JsonFieldReader::ReportUnknownKeys() {
  for (const auto& [key, unused] : object_.items()) {
    if (!known_.contains(key)) {
      std::string expected;
      for (const std::string& name : known_) expected += (expected.empty() ? "" : ", ") + name;
      diagnostics_->Add(path_ + "/" + key, "unknown field (expected one of: " + expected + ")");
    }
  }
}

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, double& value) {
  if (!node.is_number()) {
    diagnostics->Add(path, "expected a number, found " + DescribeJson(node));
    return;
  }
  value = node.get<double>();
}

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, int& value) {
  if (!node.is_number_integer() || node.get<long long>() < std::numeric_limits<int>::min() ||
      node.get<long long>() > std::numeric_limits<int>::max()) {
    diagnostics->Add(path, "expected an integer, found " + DescribeJson(node));
    return;
  }
  value = node.get<int>();
}

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, std::uint64_t& value) {
  if (!node.is_number_unsigned()) {
    diagnostics->Add(path, "expected a non-negative integer, found " + DescribeJson(node));
    return;
  }
  value = node.get<std::uint64_t>();
}

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, bool& value) {
  if (!node.is_boolean()) {
    diagnostics->Add(path, "expected true or false, found " + DescribeJson(node));
    return;
  }
  value = node.get<bool>();
}

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics, std::string& value) {
  if (!node.is_string()) {
    diagnostics->Add(path, "expected a string, found " + DescribeJson(node));
    return;
  }
  value = node.get<std::string>();
}

namespace {
template <int N>
void ReadVector(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
                Eigen::Matrix<double, N, 1>& value) {
  if (!node.is_array() || node.size() != N) {
    diagnostics->Add(path, "expected an array of " + std::to_string(N) + " numbers, found " + DescribeJson(node));
    return;
  }
  for (int i = 0; i < N; ++i)
    ReadJson(node[static_cast<std::size_t>(i)], path + "/" + std::to_string(i), diagnostics, value[i]);
}
}  // namespace

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
              Eigen::Vector2d& value) {
  ReadVector<2>(node, path, diagnostics, value);
}

void ReadJson(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics,
              Eigen::Vector3d& value) {
  ReadVector<3>(node, path, diagnostics, value);
}

nlohmann::json ToJson(double value) { return value; }
nlohmann::json ToJson(int value) { return value; }
nlohmann::json ToJson(std::uint64_t value) { return value; }
nlohmann::json ToJson(bool value) { return value; }
nlohmann::json ToJson(const std::string& value) { return value; }
nlohmann::json ToJson(const Eigen::Vector2d& value) { return nlohmann::json::array({value.x(), value.y()}); }
nlohmann::json ToJson(const Eigen::Vector3d& value) { return nlohmann::json::array({value.x(), value.y(), value.z()}); }

}  // namespace ridgeline::campaigns
