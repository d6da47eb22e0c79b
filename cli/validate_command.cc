#include "cli/commands.h"

#include <iostream>

#include "campaigns/campaign_spec.h"
#include "cli/command_line.h"
#include "sim/world_extent.h"

namespace ridgeline::cli {
const CommandSpec kValidateSpec{
    "validate", "SPEC",
    "Check a spec without flying; print its variants and dispersions and warn about invalid drawn scenarios.",
    std::span<const OptionSpec>{}, "ridgeline validate campaigns/specs/undulating.json"};

int ValidateCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kValidateSpec);
  const std::string spec_path = RequireOneSpec(line.positionals(), "validate");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  std::cout << spec_path << ": valid campaign \"" << spec.name << "\", seed " << spec.seed << ", " << spec.flights
            << " flights x " << spec.variants.size() << " variants (";
  for (std::size_t i = 0; i < spec.variants.size(); ++i) std::cout << (i ? ", " : "") << spec.variants[i].name;
  std::cout << ")";
  if (!spec.dispersions.empty()) {
    std::cout << ", " << spec.dispersions.size() << " dispersions (";
    for (std::size_t i = 0; i < spec.dispersions.size(); ++i) {
      std::cout << (i ? ", " : "") << spec.dispersions[i].path << ": " << EnumName(spec.dispersions[i].kind);
    }
    std::cout << ")";
  }
  std::cout << "\n";
  // Drawn scenarios that break a range check are flown as infrastructure
  // errors, tracks that leave the world end as left_world; warn about both.
  // Without dispersions every flight of a variant flies flight 0's track.
  int invalid = 0;
  std::string first;
  sim::LeavingTracks leaving;
  const int drawn_flights = spec.dispersions.empty() ? 1 : spec.flights;
  for (int flight = 0; flight < drawn_flights; ++flight) {
    const nlohmann::json parameters = campaigns::DrawParameters(spec, flight);
    for (const campaigns::VariantSpec& variant : spec.variants) {
      const campaigns::FlightSetup setup = campaigns::PrepareFlight(spec, variant, flight, parameters);
      if (!setup.problems.empty()) {
        if (invalid++ == 0) first = setup.problems.front();
      } else {
        leaving.Check(flight, spec.dispersions.empty() ? spec.flights - 1 : flight, variant.name, setup.scenario);
      }
    }
  }
  if (invalid > 0) {
    std::cout << "warning: " << invalid << " drawn (flight, variant) scenarios are invalid and would be recorded as "
              << "infrastructure errors; first: " << first << "\n";
  }
  if (leaving.count() > 0) std::cout << leaving.Warning(spec_path) << "\n";
  return 0;
}

}  // namespace ridgeline::cli
