#include "cli/commands.h"
#include "cli/rare_event_cli.h"

namespace ridgeline::cli {
namespace {

constexpr OptionSpec kEstimateOptions[] = {
    {"variant", "V", "the variant to fly (required)"},
    {"requirement", "R", "margin to estimate P(margin <= 0) of: crash, diverged, floor_breach or a gate's name"},
    {"out", "DIR", "directory for the records, manifest.json and estimate.json (required)"},
    {"method", "M", "importance (cross-entropy adaptive importance sampling, default) or subset (subset simulation)"},
    {"budget", "N", "flights at most [-] in [1, 10000000] (default 10000)"},
    {"target-cov", "C", "stop at this coefficient of variation [-] (default 0.2; 0 = spend the budget)"},
    {"batch", "N", "flights per stage or level [-] (default 1000)"},
    {"confidence", "C", "two-sided confidence of the interval [-] in (0, 1) (default 0.95)"},
    {"threads", "N", "worker threads [-] in [1, 1024] (default: every core); results do not depend on it"},
    {"resume", nullptr, "continue the run in DIR: keep its verified records"},
    {"force", nullptr, "start over in a non-empty DIR (removes only what Ridgeline wrote there)"},
    {"no-progress", nullptr, "print no progress lines"},
    kRareEventShardOption,
    kShardCountOption,
    kShardWaitOption,
};

}  // namespace

const CommandSpec kEstimateSpec{
    "estimate", "SPEC --variant V --requirement R --out DIR [options]",
    "Estimate a rare failure probability P(margin of R <= 0) over the spec's dispersions with far fewer flights\n"
    "than plain Monte Carlo; every flight is an ordinary record. `gate DIR` decides rate gates on the estimate.",
    kEstimateOptions,
    "ridgeline estimate campaigns/specs/rare_ramp_1e5.json --variant cascade --requirement floor_breach --out "
    "out/rare"};

int EstimateCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kEstimateSpec);
  const std::string method = line.Value("method").value_or("importance");
  if (method != "importance" && method != "subset") {
    throw UsageError("--method: expected importance or subset, got \"" + method + "\"");
  }
  return RunRareEventCommand(
      line, "estimate",
      method == "subset" ? campaigns::RareEventMethod::kSubset : campaigns::RareEventMethod::kImportance, std::nullopt);
}

}  // namespace ridgeline::cli
