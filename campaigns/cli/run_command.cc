#include "campaigns/cli/commands.h"

#include <iostream>
#include <stdexcept>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/cli/command_line.h"

namespace ridgeline::cli {

int RunCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, {"out", "threads", "flights", "variants"}, {"force"});
  const std::string spec_path = RequireOneSpec(line.positionals(), "run");
  const auto out = line.Value("out");
  if (!out) throw UsageError("run needs --out DIR");
  campaigns::RunOptions options;
  options.output_directory = *out;
  options.threads = static_cast<int>(line.Integer("threads", 0, 1, 1024));
  options.flights = static_cast<int>(line.Integer("flights", 0, 1, campaigns::CampaignSpec::kMaxFlights));
  if (const auto variants = line.Value("variants")) options.variants = SplitComma(*variants);
  options.force = line.Has("force");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  campaigns::CampaignRunSummary run;
  try {
    run = campaigns::RunCampaign(spec, options);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  std::cout << "campaign " << spec.name << ": " << run.flights_flown << " flights (" << run.variants
            << " variants x " << run.flights_per_variant << "), " << run.crashed << " crashed, " << run.diverged
            << " diverged\n";
  for (const auto& [name, variant] : run.summary["variants"].items()) {
    const nlohmann::json& adjustment = variant["adjustment_time_s"];
    std::cout << "  " << name << ": adjustment time " << adjustment["min"] << " .. " << adjustment["max"]
              << " s (mean " << adjustment["mean"] << ", " << adjustment["count"] << " events, "
              << variant["unsettled_events"] << " unsettled), min clearance " << variant["min_clearance_m"]["min"]
              << " m\n";
  }
  std::cout << "records and summary: " << *out << "/summary.json\n";
  return 0;
}

}  // namespace ridgeline::cli
