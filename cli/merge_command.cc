#include "cli/commands.h"

#include <iostream>

#include "campaigns/campaign_merge.h"
#include "campaigns/record_store.h"
#include "cli/command_line.h"
#include "cli/output_guard.h"

namespace ridgeline::cli {

namespace {

constexpr OptionSpec kMergeOptions[] = {
    {"out", "DIR", "merged campaign directory to write (required)"},
    {"force", nullptr, "overwrite a non-empty DIR"},
};

}  // namespace

const CommandSpec kMergeSpec{"merge", "DIR... --out DIR [--force]",
                             "Merge the directories of a sharded run into one byte-identical to an unsharded run.",
                             kMergeOptions, "ridgeline merge out/shard_0 out/shard_1 --out out/merged"};

int MergeCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kMergeSpec);
  const auto out = line.Value("out");
  if (!out) throw UsageError("merge needs --out DIR");
  if (line.positionals().empty()) throw UsageError("merge needs the shard directories DIR...");
  if (const std::string problem = ExistingDirectoryProblem(*out, line.Has("force")); !problem.empty()) {
    std::cerr << "ridgeline: " << problem << "\n";
    return kExitCannotCreate;
  }
  campaigns::MergeSummary summary;
  try {
    summary = campaigns::MergeShards(line.positionals(), *out, line.Has("force"));
  } catch (const campaigns::MergeError& error) {
    std::cerr << "ridgeline: merge refused:\n" << error.what();
    return kExitInput;
  } catch (const campaigns::RecordError& error) {  // a shard record that fails while copying
    std::cerr << "ridgeline: merge refused:\n" << error.what() << "\n";
    return kExitInput;
  } catch (const std::runtime_error& error) {  // disk full, permission denied
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  std::cout << "merged " << summary.records << " records from " << summary.directories << " shard directories into "
            << *out << "\n";
  return 0;
}

}  // namespace ridgeline::cli
