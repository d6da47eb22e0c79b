#include "results/flight_record.h"

#include <charconv>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "results/flight_margins.h"
#include "results/flight_table.h"
#include "results/json_input.h"

namespace ridgeline::results {
namespace {

constexpr const char* kOutcomeKey = "outcome";
constexpr const char* kErrorKey = "error";
constexpr const char* kAttemptsKey = "attempts";
constexpr std::string_view kRecordExtension = ".json";

std::string String(const nlohmann::json& value, const std::string& source, const std::string& path) {
  if (!value.is_string()) throw InputError(source + ": " + path + ": expected a string, found " + EchoJson(value));
  return value.get<std::string>();
}

std::string OutcomeNames() {
  std::string names;
  for (const FlightOutcome outcome : {FlightOutcome::kCompleted, FlightOutcome::kCrashed, FlightOutcome::kDiverged,
                                      FlightOutcome::kInfrastructureError, FlightOutcome::kLeftWorld}) {
    names += (names.empty() ? "" : ", ") + std::string(OutcomeName(outcome));
  }
  return names;
}

}  // namespace

const nlohmann::json& RequiredField(const nlohmann::json& node, const std::string& key, const std::string& source,
                                    const std::string& path) {
  if (!node.is_object() || !node.contains(key)) {
    throw InputError(source + ": " + path + "/" + key + ": missing (expected in a flight record)");
  }
  return node.at(key);
}

nlohmann::json FlightRecord::ResultJson() const {
  nlohmann::json result = summary;
  result[kOutcomeKey] = OutcomeName(outcome);
  if (error) result[kErrorKey] = *error;
  if (attempts) result[kAttemptsKey] = *attempts;
  return result;
}

nlohmann::json FlightRecord::ToJson() const {
  nlohmann::json record;
  record["campaign"] = campaign;
  record["variant"] = variant;
  record["flight"] = flight;
  record["seed"] = seed;
  record["parameters"] = parameters;
  record["world_hash"] = world_hash ? nlohmann::json(*world_hash) : nlohmann::json(nullptr);
  record["result"] = ResultJson();
  if (margins) {
    record["margins"] = MarginsToJson(*margins);
    record["log_density"] = log_density ? nlohmann::json(*log_density) : nlohmann::json(nullptr);
  }
  if (!set_paths.empty()) record["set"] = set_paths;
  return record;
}

std::string FlightRecord::Divergence() const {
  if (outcome != FlightOutcome::kDiverged) return "";
  const auto found = summary.find("divergence");
  return found != summary.end() && found->second.is_string() ? found->second.get<std::string>() : "non_finite";
}

std::optional<double> FlightRecord::MinClearance() const {
  const auto found = summary.find("min_clearance_m");
  if (found == summary.end() || !found->second.is_number()) return std::nullopt;
  return found->second.get<double>();
}

const nlohmann::json& FlightRecord::Events() const {
  static const nlohmann::json kNone = nlohmann::json::array();
  const auto found = summary.find("events");
  return found != summary.end() ? found->second : kNone;
}

FlightRecord FlightRecord::FromJson(const nlohmann::json& record, const std::string& source) {
  FlightRecord typed;
  typed.variant = String(RequiredField(record, "variant", source, ""), source, "/variant");
  typed.flight = RequiredInteger<int>(RequiredField(record, "flight", source, ""), source, "/flight");
  if (typed.flight < 0) {
    throw InputError(source + ": /flight: expected a flight index >= 0, found " + std::to_string(typed.flight));
  }
  typed.seed = RequiredInteger<std::uint64_t>(RequiredField(record, "seed", source, ""), source, "/seed");
  if (record.contains("campaign")) typed.campaign = String(record["campaign"], source, "/campaign");
  if (record.contains("parameters")) {
    const nlohmann::json& parameters = record["parameters"];
    if (!parameters.is_object()) {
      throw InputError(source + ": /parameters: expected an object of drawn values, found " + EchoJson(parameters));
    }
    typed.parameters = parameters.get<nlohmann::json::object_t>();
  }
  if (record.contains("world_hash") && !record["world_hash"].is_null()) {
    typed.world_hash = String(record["world_hash"], source, "/world_hash");
  }
  if (record.contains("margins")) typed.margins = MarginsFromJson(record["margins"], source, "/margins");
  if (record.contains("log_density") && !record["log_density"].is_null()) {
    if (!record["log_density"].is_number()) {
      throw InputError(source + ": /log_density: expected a number or null, found " + EchoJson(record["log_density"]));
    }
    typed.log_density = record["log_density"].get<double>();
  }
  if (record.contains("set")) {
    const nlohmann::json& set = record["set"];
    if (!set.is_array())
      throw InputError(source + ": /set: expected an array of dispersion paths, found " + EchoJson(set));
    for (std::size_t i = 0; i < set.size(); ++i) {
      typed.set_paths.push_back(String(set[i], source, "/set/" + std::to_string(i)));
    }
  }
  const nlohmann::json& result = RequiredField(record, "result", source, "");
  if (!result.is_object()) throw InputError(source + ": /result: expected an object, found " + EchoJson(result));
  const nlohmann::json& outcome = RequiredField(result, kOutcomeKey, source, "/result");
  const std::optional<FlightOutcome> parsed =
      outcome.is_string() ? ParseFlightOutcome(outcome.get<std::string>()) : std::nullopt;
  if (!parsed) {
    throw InputError(source + ": /result/outcome: expected one of " + OutcomeNames() + ", found " + EchoJson(outcome));
  }
  typed.outcome = *parsed;
  typed.summary = result.get<nlohmann::json::object_t>();
  typed.summary.erase(kOutcomeKey);
  if (const auto found = typed.summary.find(kErrorKey); found != typed.summary.end()) {
    typed.error = String(found->second, source, "/result/error");
    typed.summary.erase(found);
  }
  if (const auto found = typed.summary.find(kAttemptsKey); found != typed.summary.end()) {
    typed.attempts = RequiredInteger<int>(found->second, source, "/result/attempts");
    if (*typed.attempts < 1) {
      throw InputError(source + ": /result/attempts: expected an integer >= 1, found " +
                       std::to_string(*typed.attempts));
    }
    typed.summary.erase(found);
  }
  if (const auto found = typed.summary.find("events"); found != typed.summary.end() && !found->second.is_array()) {
    throw InputError(source + ": /result/events: expected an array of events");
  }
  return typed;
}

std::string RecordFileName(int flight) {
  if (flight < 0) throw std::invalid_argument("a record's flight index must be >= 0, not " + std::to_string(flight));
  char name[32];
  std::snprintf(name, sizeof(name), "%06d", flight);
  return std::string(name) + std::string(kRecordExtension);
}

std::filesystem::path RecordPath(const std::filesystem::path& campaign_directory, const std::string& variant,
                                 int flight) {
  return campaign_directory / "flights" / variant / RecordFileName(flight);
}

std::optional<int> ParseRecordFileName(std::string_view file_name) {
  if (!file_name.ends_with(kRecordExtension)) return std::nullopt;
  const std::string_view digits = file_name.substr(0, file_name.size() - kRecordExtension.size());
  int flight = 0;
  const auto [end, status] = std::from_chars(digits.data(), digits.data() + digits.size(), flight);
  if (status != std::errc() || end != digits.data() + digits.size() || flight < 0) return std::nullopt;
  // Exactly the name RecordFileName writes: no sign, no short or extra padding.
  if (RecordFileName(flight) != file_name) return std::nullopt;
  return flight;
}

}  // namespace ridgeline::results
