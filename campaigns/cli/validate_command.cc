#include "campaigns/cli/commands.h"

#include <iostream>

#include "campaigns/campaign_spec.h"
#include "campaigns/cli/command_line.h"

namespace ridgeline::cli {

const CommandSpec kValidateSpec{
    "validate", "SPEC",
    "Check a spec without flying; print its variants and dispersions and warn about invalid drawn scenarios.",
    std::span<const OptionSpec>{}, "ridgeline validate campaigns/specs/undulating.json"};

int ValidateCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kValidateSpec);
  const std::string spec_path = RequireOneSpec(line.positionals(), "validate");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  std::cout << spec_path << ": valid campaign \"" << spec.name << "\", seed " << spec.seed << ", "
            << spec.flights << " flights x " << spec.variants.size() << " variants (";
  for (std::size_t i = 0; i < spec.variants.size(); ++i) std::cout << (i ? ", " : "") << spec.variants[i].name;
  std::cout << ")";
  if (!spec.dispersions.empty()) {
    std::cout << ", " << spec.dispersions.size() << " dispersions (";
    for (std::size_t i = 0; i < spec.dispersions.size(); ++i) {
      std::cout << (i ? ", " : "") << spec.dispersions[i].path << ": " << spec.dispersions[i].kind;
    }
    std::cout << ")";
  }
  std::cout << "\n";
  // Drawn scenarios that break a range check are flown as infrastructure errors; warn about them.
  int invalid = 0;
  std::string first;
  if (!spec.dispersions.empty()) {
    for (int flight = 0; flight < spec.flights; ++flight) {
      const nlohmann::json parameters = campaigns::DrawParameters(spec, flight);
      for (const campaigns::VariantSpec& variant : spec.variants) {
        const campaigns::FlightSetup setup = campaigns::PrepareFlight(spec, variant, flight, parameters);
        if (!setup.problems.empty()) {
          if (invalid++ == 0) first = setup.problems.front();
        }
      }
    }
  }
  if (invalid > 0) {
    std::cout << "warning: " << invalid << " drawn (flight, variant) scenarios are invalid and would be recorded as "
              << "infrastructure errors; first: " << first << "\n";
  }
  return 0;
}

}  // namespace ridgeline::cli
