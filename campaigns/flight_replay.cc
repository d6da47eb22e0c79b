#include "campaigns/flight_replay.h"

#include <filesystem>
#include <stdexcept>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/input_files.h"
#include "campaigns/record_store.h"
#include "results/flight_record.h"

namespace ridgeline::campaigns {

ReplayResult ReplayFlight(const std::string& directory, const std::string& variant_name, int flight,
                          sim::FlightStepSink* step_sink) {
  const RecordStore store(directory);
  const std::string source = (std::filesystem::path(directory) / "manifest.json").string();
  const CampaignSpec spec = ParseCampaignSpec(store.manifest().at("spec"), source);
  RefuseChangedInputs(store.manifest(), spec.inputs, source);
  const VariantSpec* variant = spec.FindVariant(variant_name);
  if (variant == nullptr) throw std::invalid_argument(source + ": no variant \"" + variant_name + "\"");
  if (flight < 0 || flight >= store.flights_per_variant()) {
    throw std::invalid_argument(source + ": flight " + std::to_string(flight) + " outside [0, " +
                                std::to_string(store.flights_per_variant()) + ")");
  }
  const std::filesystem::path path = results::RecordPath(store.directory(), variant_name, flight);
  if (!store.Read(variant_name, flight)) throw RecordError(path.string() + ": no such record");
  ReplayResult result;
  result.recorded_format = store.manifest().value("format", "");
  result.recorded = ParseRecord(ReadWholeFile(path), path.string());
  // A flight flown at given values (FlyRecordAt, "set") flies them again; every other value is drawn.
  const results::FlightRecord recorded = results::FlightRecord::FromJson(result.recorded, path.string());
  results::FlightRecord replayed;
  if (recorded.set_paths.empty()) {
    replayed = FlyRecord(spec, *variant, flight, 1, 0.0, nullptr, step_sink);
  } else {
    nlohmann::json parameters = DrawParameters(spec, flight);
    for (const std::string& set_path : recorded.set_paths) {
      const auto value = recorded.parameters.find(set_path);
      if (value == recorded.parameters.end() || !parameters.contains(set_path)) {
        throw RecordError(path.string() + ": /set: \"" + set_path + "\" is no dispersion of the record's parameters");
      }
      parameters[set_path] = value->second;
    }
    replayed = FlyRecordAt(spec, *variant, flight, parameters, recorded.set_paths, 1, 0.0, nullptr, step_sink);
  }
  result.replayed = SealRecord(replayed.ToJson());
  result.identical = RecordFileText(result.replayed) == RecordFileText(result.recorded);
  for (const nlohmann::json& operation : nlohmann::json::diff(result.recorded, result.replayed)) {
    result.differences.push_back(operation["path"].get<std::string>());
  }
  return result;
}

}  // namespace ridgeline::campaigns
