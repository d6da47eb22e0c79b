#include <iostream>

#include "campaigns/atomic_file.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/output_guard.h"
#include "results/flight_table_loader.h"
#include "results/paired_comparison.h"

namespace ridgeline::cli {

namespace {

constexpr OptionSpec kCompareOptions[] = {
    {"baseline", "V", "baseline variant (one DIR; default: the first variant)"},
    {"json", "FILE", "JSON output (default LAST_DIR/comparison.json)"},
    {"markdown", "FILE", "Markdown output (default LAST_DIR/comparison.md)"},
    {"resamples", "N", "bootstrap resamples [-] in [100, 1000000] (default 2000)"},
    {"confidence", "P", "confidence level of the intervals [-] in (0, 1) (default 0.95)"},
    {"force", nullptr, "overwrite existing --json / --markdown files"},
};

}  // namespace

const CommandSpec kCompareSpec{
    "compare", "DIR [--baseline V] | DIR_A DIR_B [options]",
    "Paired comparison of variants against a baseline, or of two runs of one spec, on common random numbers.",
    kCompareOptions, "ridgeline compare out/carton_box --baseline pid"};

int CompareCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kCompareSpec);
  const auto& positionals = line.positionals();
  if (positionals.empty() || positionals.size() > 2) {
    throw UsageError("compare needs DIR (variants against a baseline variant) or DIR_A DIR_B (same spec)");
  }
  results::ComparisonOptions options;
  options.resamples = static_cast<int>(line.Integer("resamples", 2000, 100, 1'000'000));
  if (const auto confidence = line.Value("confidence")) {
    try {
      options.confidence = std::stod(*confidence);
    } catch (const std::exception&) {
      options.confidence = -1.0;
    }
    if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
      throw UsageError("--confidence expects a number in (0, 1), got \"" + *confidence + "\"");
    }
  }
  try {
    const results::FlightTable a = results::LoadFlightTable(positionals[0]);
    std::vector<results::ComparisonReport> reports;
    if (positionals.size() == 2) {
      if (line.Has("baseline")) throw UsageError("--baseline applies to one DIR only");
      reports = results::CompareCampaigns(a, results::LoadFlightTable(positionals[1]), options);
    } else {
      const std::string baseline = line.Value("baseline").value_or(a.variants.front());
      reports = results::CompareVariants(a, baseline, options);
      if (reports.empty()) throw results::InputError(positionals[0] + ": only one variant, nothing to compare");
    }
    const std::string markdown = results::ToMarkdown(reports);
    const std::string json_path = line.Value("json").value_or(positionals.back() + "/comparison.json");
    const std::string markdown_path = line.Value("markdown").value_or(positionals.back() + "/comparison.md");
    // Defaults in DIR are compare's own files; given paths need --force to be overwritten.
    const bool json_force = line.Has("force") || !line.Value("json");
    const bool markdown_force = line.Has("force") || !line.Value("markdown");
    for (const auto& [path, force] : {std::pair{json_path, json_force}, std::pair{markdown_path, markdown_force}}) {
      const std::string problem = ExistingFileProblem(path, force);
      if (!problem.empty()) {
        std::cerr << "ridgeline: " << problem << "\n";
        return kExitCannotCreate;
      }
    }
    if (const int status = WriteOutputFile(json_path, results::ToJson(reports).dump(2) + "\n", json_force);
        status != 0) {
      return status;
    }
    if (const int status = WriteOutputFile(markdown_path, markdown, markdown_force); status != 0) return status;
    std::cout << markdown << "json: " << json_path << "\nmarkdown: " << markdown_path << "\n";
  } catch (const results::InputError& error) {
    std::cerr << "ridgeline: input refused:\n" << error.what() << "\n";
    return kExitInput;
  }
  return 0;
}

}  // namespace ridgeline::cli
