#include <filesystem>
#include <iostream>

#include "campaigns/atomic_file.h"
#include "cli/campaign_gates.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/output_guard.h"
#include "cli/table_options.h"
#include "results/flight_table_loader.h"
#include "results/gates.h"
#include "results/sequential_gates.h"

namespace ridgeline::cli {

namespace {

constexpr OptionSpec kGateOptions[] = {
    {"gates", "FILE", "gates file (default: the spec's gates in DIR/manifest.json)"},
    {"junit", "FILE", "JUnit XML output (default DIR/gates.junit.xml)"},
    {"markdown", "FILE", "Markdown output (default DIR/gates.md)"},
    {"floor", "M", "floor clearance [m] that counts as a crash, instead of the records'"},
    {"json", nullptr, "print the verdicts as JSON"},
    {"force", nullptr, "overwrite existing --junit / --markdown files"},
};

}  // namespace

const CommandSpec kGateSpec{
    "gate", "DIR [options]",
    "Judge a campaign's release gates on their confidence bounds: exit 0 pass, 1 fail, 2 inconclusive.", kGateOptions,
    "ridgeline gate out/carton_box --junit out/gates.xml"};

int GateCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kGateSpec);
  if (line.positionals().size() != 1) throw UsageError("gate needs exactly one campaign DIR");
  const std::string directory = line.positionals()[0];
  std::vector<results::GateResult> evaluated;
  try {
    const results::FlightTableOptions options = TableOptions(line);
    const results::FlightTable table = results::LoadFlightTable(directory, options);
    const CampaignGates gates = EvaluateCampaignGates(directory, table, line.Value("gates"));
    if (!gates.any) throw results::InputError(directory + ": the campaign's spec has no \"gates\"; pass --gates FILE");
    evaluated = gates.results;
    if (!line.Has("json")) {
      for (const results::SequentialGateResult& gate : gates.sequential) {
        std::cout << "sequential: " << gate.result.variant << " / " << gate.result.gate.name << ": "
                  << results::SequentialTestName(gate.test);
        if (gate.decided_at > 0) std::cout << ", decided at " << gate.decided_at << " flights";
        std::cout << " (" << gate.looks << " looks)\n";
      }
    }
    const std::string& source = gates.source;
    if (evaluated.empty()) throw results::InputError(source + ": no gates to evaluate");
    // The default files in DIR are gate's own and rewritten on every call; a
    // path given with --junit / --markdown is not overwritten without --force.
    const std::string junit = line.Value("junit").value_or(directory + "/gates.junit.xml");
    const std::string markdown = line.Value("markdown").value_or(directory + "/gates.md");
    const bool junit_force = line.Has("force") || !line.Value("junit");
    const bool markdown_force = line.Has("force") || !line.Value("markdown");
    for (const auto& [path, force] : {std::pair{junit, junit_force}, std::pair{markdown, markdown_force}}) {
      const std::string problem = ExistingFileProblem(path, force);
      if (!problem.empty()) {
        std::cerr << "ridgeline: " << problem << "\n";
        return kExitCannotCreate;
      }
    }
    if (const int status =
            WriteOutputFile(junit, results::GatesJUnitXml(evaluated, "ridgeline." + table.campaign), junit_force);
        status != 0) {
      return status;
    }
    if (const int status = WriteOutputFile(markdown, results::GatesMarkdown(evaluated), markdown_force); status != 0) {
      return status;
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
