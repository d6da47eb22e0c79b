#include "cli/campaign_gates.h"

#include <filesystem>

#include "campaigns/rare_event_run.h"
#include "results/flight_table_loader.h"
#include "results/rare_event_gate.h"

namespace ridgeline::cli {
namespace {

/// The gates file, else the spec's gates in the manifest (null when it has none); `*source` says which.
nlohmann::json FixedGatesJson(const std::string& directory, const std::optional<std::string>& gates_file,
                              std::string* source) {
  if (gates_file) {
    *source = *gates_file;
    return results::ReadJsonFile(*gates_file);
  }
  *source = directory + "/manifest.json /spec/gates";
  return results::LoadCampaignGates(directory);
}

/// The gates of a rare-event run (campaigns/rare_event_run.h), decided on its estimate.json.
CampaignGates EvaluateRareEventGates(const std::string& directory, const nlohmann::json& plan,
                                     const std::optional<std::string>& gates_file) {
  CampaignGates gates;
  const nlohmann::json gates_json = FixedGatesJson(directory, gates_file, &gates.source);
  if (gates_json.is_null() && !gates_file) return gates;
  const std::vector<results::GateSpec> specs = results::ParseGates(gates_json, gates.source);
  if (!plan.is_object() || !plan.contains("variant") || !plan["variant"].is_string() || !plan.contains("requirement") ||
      !plan["requirement"].is_string() || !plan.contains("kind") || !plan["kind"].is_string()) {
    throw results::InputError(directory +
                              "/manifest.json: /rare_event: expected kind, variant and requirement strings");
  }
  nlohmann::json result;
  try {
    result = campaigns::ReadRareEventResult(directory);
  } catch (const std::runtime_error& error) {
    throw results::InputError(std::string(error.what()) +
                              " (a rare-event run writes it when it finishes; --resume the run to finish it)");
  }
  results::RareEventEvidence evidence;
  evidence.estimate = campaigns::RareEventEstimateFromJson(result["estimate"]);
  evidence.variant = plan["variant"].get<std::string>();
  evidence.requirement = plan["requirement"].get<std::string>();
  evidence.search = plan["kind"] == "search";
  evidence.not_evidence = result.value("not_evidence", 0L);
  gates.results = results::DecideRareEventGates(evidence, specs);
  gates.any = true;
  return gates;
}

}  // namespace

CampaignGates EvaluateCampaignGates(const std::string& directory, const results::FlightTable& table,
                                    const std::optional<std::string>& gates_file) {
  CampaignGates gates;
  nlohmann::json gates_json;
  const nlohmann::json manifest = results::LoadCampaignManifest(directory);
  const nlohmann::json* plan =
      manifest.is_object() && manifest.contains("until_decided") && !gates_file ? &manifest["until_decided"] : nullptr;
  if (plan != nullptr) {
    // An until-decided campaign (docs/distributed.md#until-decided-batch-by-batch): its plan's gates, sequentially.
    gates_json = plan->value("gates", nlohmann::json());
    gates.source = directory + "/manifest.json /until_decided/gates";
    if (!plan->contains("batch") || !(*plan)["batch"].is_number_integer() || (*plan)["batch"].get<long>() < 1 ||
        !plan->contains("max_flights") || !(*plan)["max_flights"].is_number_integer() ||
        (*plan)["max_flights"].get<long>() < (*plan)["batch"].get<long>()) {
      throw results::InputError(directory +
                                "/manifest.json: /until_decided: expected batch >= 1 and max_flights >= batch");
    }
    const results::SequentialPlan sequential{(*plan)["batch"].get<long>(), (*plan)["max_flights"].get<long>()};
    gates.sequential =
        results::EvaluateSequentialGates(table, results::ParseGates(gates_json, gates.source), sequential);
    gates.results = results::GateResults(gates.sequential);
    gates.any = true;
    return gates;
  }
  const nlohmann::json* rare =
      manifest.is_object() && manifest.contains("rare_event") ? &manifest["rare_event"] : nullptr;
  if (rare != nullptr) return EvaluateRareEventGates(directory, *rare, gates_file);
  gates_json = FixedGatesJson(directory, gates_file, &gates.source);
  if (gates_json.is_null() && !gates_file) return gates;
  gates.results = results::EvaluateGates(table, results::ParseGates(gates_json, gates.source));
  gates.any = true;
  return gates;
}

std::string CampaignStopText(const std::string& directory) {
  const std::string path = directory + "/summary.json";
  if (!std::filesystem::exists(path)) return "a fixed number of flights";
  const nlohmann::json summary = results::ReadJsonFile(path);
  const auto until = summary.find("until_decided");
  if (until == summary.end() || !until->is_object()) return "a fixed number of flights";
  const auto text = [&](const char* key) {
    const auto found = until->find(key);
    return found == until->end() ? std::string("?") : found->is_string() ? found->get<std::string>() : found->dump();
  };
  return "until decided: " + text("stop_reason") + " at " + text("flights_per_variant") +
         " flights per variant (batches of " + text("batch") + ", cap " + text("max_flights") + ")";
}

}  // namespace ridgeline::cli
