/// @file
/// The `ridgeline` command-line tool: dispatch to the subcommands of
/// commands.h and the mapping of errors to exit codes.

#include <algorithm>
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include "campaigns/spec_json.h"
#include "campaigns/version.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "core/heap_reuse.h"

namespace ridgeline::cli {
namespace {

/// Subcommand table: add a line per command.
struct CommandEntry {
  Command run;
  const CommandSpec* spec;
};
const CommandEntry kCommands[] = {
    {FlyCommand, &kFlySpec},
    {RunCommand, &kRunSpec},
    {ValidateCommand, &kValidateSpec},
    {ReplayCommand, &kReplaySpec},
    {MergeCommand, &kMergeSpec},
    {GateCommand, &kGateSpec},
    {CompareCommand, &kCompareSpec},
    {ReportCommand, &kReportSpec},
    {WorldCommand, &kWorldSpec},
    {TuneCommand, &kTuneSpec},
    {PaperCommand, &kPaperSpec},
    {BenchCommand, &kBenchSpec},
    {SensitivityCommand, &kSensitivitySpec},
    {EstimateCommand, &kEstimateSpec},
    {SearchCommand, &kSearchSpec},
};

std::string Usage() {
  std::string text =
      "usage: ridgeline <command> [options]   (ridgeline <command> --help for its options)\n\ncommands:\n";
  for (const CommandEntry& entry : kCommands) {
    std::string summary = entry.spec->summary;
    summary.resize(std::min(summary.size(), summary.find('\n')));
    text += std::string("  ") + entry.spec->name + " " + entry.spec->synopsis + "\n      " + summary + "\n";
  }
  text += "  version\n      print the version and git revision\n";
  text +=
      "\nexit codes: 0 success, 1 gate failed (or a replay differs), 2 gates inconclusive, 64 usage error,\n"
      "65 input refused, 70 internal error, 73 output cannot be created or is in use, 130 interrupted\n";
  return text;
}

const CommandEntry* FindCommand(const std::string& name) {
  for (const CommandEntry& entry : kCommands) {
    if (name == entry.spec->name) return &entry;
  }
  return nullptr;
}

int Main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "help" || all[0] == "--help" || all[0] == "-h") {
    if (all.size() == 2 && FindCommand(all[1]) != nullptr) {
      std::cout << HelpText(*FindCommand(all[1])->spec);
      return 0;
    }
    std::cout << Usage();
    return all.empty() ? kExitUsage : 0;
  }
  const std::string& command = all[0];
  const std::vector<std::string> arguments(all.begin() + 1, all.end());
  try {
    if (const CommandEntry* entry = FindCommand(command)) return entry->run(arguments);
    if (command == "version" || command == "--version") {
      std::cout << "ridgeline " << campaigns::kVersion << " (" << campaigns::kGitRevision << ")\n";
      return 0;
    }
    throw UsageError("unknown command \"" + command + "\"");
  } catch (const HelpRequest& help) {
    std::cout << help.text;
    return 0;
  } catch (const UsageError& error) {
    const CommandEntry* entry = FindCommand(command);
    std::cerr << "ridgeline: " << error.what() << "\n\n" << (entry != nullptr ? HelpText(*entry->spec) : Usage());
    return kExitUsage;
  } catch (const campaigns::SpecError& error) {
    std::cerr << "ridgeline: spec refused:\n" << error.what() << "\n";
    return kExitInput;
  } catch (const std::exception& error) {
    std::cerr << "ridgeline: internal error: " << error.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace
}  // namespace ridgeline::cli

int main(int argc, char** argv) {
  // A file-size limit (RLIMIT_FSIZE) must fail the write (EFBIG, exit 73 with
  // the file named), not kill the process half-way.
  std::signal(SIGXFSZ, SIG_IGN);
  ridgeline::KeepFreedHeapForReuse();
  return ridgeline::cli::Main(argc, argv);
}
