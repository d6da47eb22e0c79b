#include <filesystem>
#include <iostream>

#include "campaigns/atomic_file.h"
#include "campaigns/cli/command_line.h"
#include "campaigns/cli/table_options.h"
#include "campaigns/cli/commands.h"
#include "results/flight_table_loader.h"
#include "results/gates.h"

namespace ridgeline::cli {

int GateCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, {"gates", "junit", "markdown", "floor"}, {"json"});
  if (line.positionals().size() != 1) throw UsageError("gate needs exactly one campaign DIR");
  const std::string directory = line.positionals()[0];
  std::vector<results::GateResult> evaluated;
  try {
    const results::FlightTableOptions options = TableOptions(line);
    const results::FlightTable table = results::LoadFlightTable(directory, options);
    nlohmann::json gates_json;
    std::string source;
    if (const auto file = line.Value("gates")) {
      gates_json = results::ReadJsonFile(*file);
      source = *file;
    } else {
      gates_json = results::LoadCampaignGates(directory);
      source = directory + "/manifest.json /spec/gates";
      if (gates_json.is_null()) {
        throw results::InputError(directory + ": the campaign's spec has no \"gates\"; pass --gates FILE");
      }
    }
    evaluated = results::EvaluateGates(table, results::ParseGates(gates_json, source));
    if (evaluated.empty()) throw results::InputError(source + ": no gates to evaluate");
    const std::string junit = line.Value("junit").value_or(directory + "/gates.junit.xml");
    const std::string markdown = line.Value("markdown").value_or(directory + "/gates.md");
    try {
      campaigns::WriteFileAtomically(junit, results::GatesJUnitXml(evaluated, "ridgeline." + table.campaign));
      campaigns::WriteFileAtomically(markdown, results::GatesMarkdown(evaluated));
    } catch (const std::runtime_error& error) {
      std::cerr << "ridgeline: " << error.what() << "\n";
      return kExitCannotCreate;
    }
    if (line.Has("json")) {
      std::cout << results::ToJson(evaluated).dump(2) << "\n";
    } else {
      std::cout << results::GatesTable(evaluated);
      std::cout << "junit: " << junit << "\nmarkdown: " << markdown << "\n";
    }
  } catch (const results::InputError& error) {
    std::cerr << "ridgeline: input refused:\n" << error.what() << "\n";
    return kExitInput;
  }
  return results::GateExitCode(evaluated);
}

}  // namespace ridgeline::cli
