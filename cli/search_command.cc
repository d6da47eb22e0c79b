#include "cli/commands.h"
#include "cli/rare_event_cli.h"

namespace ridgeline::cli {
namespace {

constexpr OptionSpec kSearchOptions[] = {
    {"variant", "V", "the variant to fly (required)"},
    {"requirement", "R", "margin to minimise: crash, diverged, floor_breach or a gate's name"},
    {"out", "DIR", "directory for the records, manifest.json and estimate.json (required)"},
    {"method", "M", "cross-entropy (the cross-entropy method on the margin, default) or cma-es"},
    {"budget", "N", "flights [-] in [1, 10000000] (default 10000)"},
    {"batch", "N", "flights per stage [-] (default 50; cma-es: its lambda, 4 + floor(3 ln d))"},
    {"reference", "DIR",
     "a finished `estimate` of the same spec, variant and requirement: compare the flights to the "
     "first failure with the 1/P plain sampling needs"},
    {"threads", "N", "worker threads [-] in [1, 1024] (default: every core); results do not depend on it"},
    {"resume", nullptr, "continue the search in DIR: keep its verified records"},
    {"force", nullptr, "start over in a non-empty DIR (removes only what Ridgeline wrote there)"},
    {"no-progress", nullptr, "print no progress lines"},
    kRareEventShardOption,
    kShardCountOption,
    kShardWaitOption,
};

}  // namespace

const CommandSpec kSearchSpec{
    "search", "SPEC --variant V --requirement R --out DIR [options]",
    "Search the spec's dispersions for the flights with the lowest margin of R and the most likely failure;\n"
    "every flight is an ordinary record (replay it with `replay DIR --flight K --variant V`).",
    kSearchOptions,
    "ridgeline search campaigns/specs/rare_ramp_1e5.json --variant cascade --requirement floor_breach --out "
    "out/search --budget 2000"};

int SearchCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kSearchSpec);
  const std::string method = line.Value("method").value_or("cross-entropy");
  if (method != "cross-entropy" && method != "cma-es") {
    throw UsageError("--method: expected cross-entropy or cma-es, got \"" + method + "\"");
  }
  return RunRareEventCommand(
      line, "search",
      method == "cma-es" ? campaigns::RareEventMethod::kCmaEs : campaigns::RareEventMethod::kCrossEntropy,
      line.Value("reference"));
}

}  // namespace ridgeline::cli
