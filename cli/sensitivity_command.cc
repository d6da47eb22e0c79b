#include <iostream>

#include "campaigns/sensitivity_analysis.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/output_guard.h"
#include "results/flight_table_loader.h"

namespace ridgeline::cli {

namespace {

constexpr OptionSpec kSensitivityOptions[] = {
    {"bootstrap", "N", "bootstrap resamples for the 95 % intervals (default 1000, 0 = point estimates)"},
    {"json", nullptr, "print DIR/sensitivity.json to stdout instead of the tables"},
};

}  // namespace

const CommandSpec kSensitivitySpec{
    "sensitivity", "DIR [options]",
    "Sobol indices (design saltelli) or Morris elementary effects (design morris) of every metric and failure\n"
    "indicator of a campaign directory; writes DIR/sensitivity.json. Flights that did not fly come first.",
    kSensitivityOptions, "ridgeline sensitivity out/ridge_sensitivity --bootstrap 500"};

int SensitivityCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kSensitivitySpec);
  if (line.positionals().size() != 1) throw UsageError("sensitivity needs exactly one campaign DIR");
  const std::string directory = line.positionals()[0];
  const int bootstrap = static_cast<int>(line.Integer("bootstrap", 1000, 0, 100'000));
  nlohmann::json analysis;
  try {
    const results::FlightTable table = results::LoadFlightTable(directory);
    const nlohmann::json manifest = results::LoadCampaignManifest(directory);
    analysis = campaigns::AnalyzeSensitivity(table, manifest.value("spec", nlohmann::json::object()), bootstrap);
  } catch (const results::InputError& error) {
    std::cerr << "ridgeline: input refused:\n" << directory << ": " << error.what() << "\n";
    return kExitInput;
  }
  if (const int status = WriteOutputFile(directory + "/sensitivity.json", analysis.dump(2) + "\n", true); status != 0) {
    return status;
  }
  if (line.Has("json")) {
    std::cout << analysis.dump(2) << "\n";
  } else {
    std::cout << campaigns::SensitivityText(analysis) << "sensitivity: " << directory << "/sensitivity.json\n";
  }
  return 0;
}

}  // namespace ridgeline::cli
