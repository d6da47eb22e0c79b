#include "campaigns/cli/commands.h"

#include <iostream>

#include "campaigns/campaign_merge.h"
#include "campaigns/cli/command_line.h"

namespace ridgeline::cli {

int MergeCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, {"out"}, {"force"});
  const auto out = line.Value("out");
  if (!out) throw UsageError("merge needs --out DIR");
  if (line.positionals().empty()) throw UsageError("merge needs the shard directories DIR...");
  campaigns::MergeSummary summary;
  try {
    summary = campaigns::MergeShards(line.positionals(), *out, line.Has("force"));
  } catch (const campaigns::MergeError& error) {
    std::cerr << "ridgeline: merge refused:\n" << error.what();
    return kExitInput;
  }
  std::cout << "merged " << summary.records << " records from " << summary.directories << " shard directories into "
            << *out << "\n";
  return 0;
}

}  // namespace ridgeline::cli
