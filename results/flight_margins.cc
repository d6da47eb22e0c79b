#include "results/flight_margins.h"

#include <cmath>
#include <limits>

#include "results/json_input.h"

namespace ridgeline::results {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Metric(const FlightRow& row, const std::string& name) {
  const auto found = row.metrics.find(name);
  return found == row.metrics.end() ? kNaN : found->second;
}

}  // namespace

std::map<std::string, double> FlightMargins(const FlightRow& row, const MarginInputs& inputs,
                                            const std::vector<GateSpec>& gates) {
  std::map<std::string, double> margins;
  const bool evidence = IsEvidence(row.outcome);
  margins[kCrashRequirement] = evidence ? inputs.crash_margin_m : kNaN;
  margins[kDivergedRequirement] = evidence ? inputs.divergence_margin : kNaN;
  margins[kFloorBreachRequirement] = evidence ? Metric(row, "min_clearance_m") - inputs.floor_clearance_m : kNaN;
  const std::map<std::string, double> failure_margins = margins;
  for (const GateSpec& gate : gates) {
    if (!gate.variant.empty() && gate.variant != row.variant) continue;
    if (failure_margins.contains(gate.name)) continue;
    double margin = kNaN;
    if (evidence && gate.statistic == "rate") {
      const auto found = failure_margins.find(gate.metric);
      margin = found == failure_margins.end() ? kNaN : found->second;
    } else if (evidence) {
      const double value = Metric(row, gate.metric);
      margin = gate.comparison == "<=" ? gate.threshold - value : value - gate.threshold;
    }
    margins[gate.name] = margin;
  }
  return margins;
}

nlohmann::json MarginsToJson(const std::map<std::string, double>& margins) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [name, margin] : margins) {
    if (std::isnan(margin)) {
      json[name] = nullptr;
    } else if (std::isinf(margin)) {
      json[name] = margin < 0.0 ? "-inf" : "inf";
    } else {
      json[name] = margin;
    }
  }
  return json;
}

std::map<std::string, double> MarginsFromJson(const nlohmann::json& node, const std::string& source,
                                              const std::string& path) {
  if (!node.is_object())
    throw InputError(source + ": " + path + ": expected an object of margins, found " + EchoJson(node));
  std::map<std::string, double> margins;
  for (const auto& [name, value] : node.items()) {
    if (value.is_number()) {
      margins[name] = value.get<double>();
    } else if (value.is_null()) {
      margins[name] = kNaN;
    } else if (value == "-inf" || value == "inf") {
      margins[name] =
          value == "-inf" ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    } else {
      throw InputError(source + ": " + path + "/" + name + ": expected a number, null, \"-inf\" or \"inf\", found " +
                       EchoJson(value));
    }
  }
  return margins;
}

}  // namespace ridgeline::results
