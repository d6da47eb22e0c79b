#include "campaigns/cli/commands.h"

#include <iostream>

#include "campaigns/campaign_spec.h"
#include "campaigns/cli/command_line.h"

namespace ridgeline::cli {

int ValidateCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, {}, {});
  const std::string spec_path = RequireOneSpec(line.positionals(), "validate");
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  std::cout << spec_path << ": valid campaign \"" << spec.name << "\", seed " << spec.seed << ", "
            << spec.flights << " flights x " << spec.variants.size() << " variants (";
  for (std::size_t i = 0; i < spec.variants.size(); ++i) std::cout << (i ? ", " : "") << spec.variants[i].name;
  std::cout << ")\n";
  return 0;
}

}  // namespace ridgeline::cli
