/// @file
/// The `ridgeline` command-line tool: dispatch to the subcommands of
/// commands.h and the mapping of errors to exit codes.

#include <csignal>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "campaigns/cli/command_line.h"
#include "campaigns/cli/commands.h"
#include "campaigns/spec_json.h"
#include "campaigns/version.h"

namespace ridgeline::cli {
namespace {

const char* const kUsage =
    "usage: ridgeline <command> [options]\n"
    "\n"
    "commands:\n"
    "  fly SPEC --variant V [--seed S] [--flight K] [--trace FILE.csv [--force]] [--json]\n"
    "      fly one flight of a campaign spec and print its summary\n"
    "  run SPEC --out DIR [--threads N] [--flights N] [--variants A,B] [--force]\n"
    "      fly every flight of every variant in parallel; write records and summary.json\n"
    "      (an existing file or non-empty output directory is never overwritten without --force)\n"
    "      [--resume] [--dry-run] [--shard I/N | --shard-count N] [--max-attempts N]\n"
    "      [--flight-time-limit S] [--no-progress]   (docs/campaigns.md)\n"
    "  replay DIR --flight K --variant V [--trace FILE.csv [--force]] [--json]\n"
    "      re-fly one recorded flight and check it reproduces its record exactly\n"
    "  merge DIR... --out DIR [--force]\n"
    "      merge the directories of a sharded run into one equal to an unsharded run\n"
    "  validate SPEC\n"
    "      check a spec without flying; print the resolved variants\n"
    "  gate DIR [--gates FILE] [--junit FILE] [--markdown FILE] [--floor M] [--json] [--force]\n"
    "      judge a campaign's gates on their confidence bounds; exit 0 pass, 1 fail, 2 inconclusive\n"
    "  compare DIR [--baseline V] | DIR_A DIR_B  [--json FILE] [--markdown FILE] [--resamples N] [--force]\n"
    "      paired comparison of variants (or of two runs of one spec) on common random numbers\n"
    "  report DIR [--out DIR] [--gates FILE] [--worst N] [--assets DIR] [--force]\n"
    "      write summary.json, flights.csv and a self-contained report.html\n"
    "  world SPEC --out DIR [--seed S] [--flight K] [--force]\n"
    "      build a world (campaign or world spec); write preview.png, heightmap.png,\n"
    "      mesh.ply, map.bt and world.json with its content hash\n"
    "  tune [--method attenuation|ziegler-nichols] [--loop single|inner|outer] [--controller p|pi|pid]\n"
    "       [--decay-ratio 0.25] [--time-base period|rise] [--derivative measurement|error]\n"
    "       [--inner-kp K --inner-ti-s T --inner-td-s T] [--thrust-gain-n K --mass-kg M --motor-time-constant-s T]\n"
    "       [--plant linear|nonlinear [--spec SPEC --variant V] [--step S] [--clearance-m H]]\n"
    "      tune a height loop on the linear model or by experiments on the 6-DOF vehicle;\n"
    "      print the gains as JSON for a spec\n"
    "  paper [--json] [--spec FILE] [--flights N] [--no-flights]\n"
    "      the paper's Table 3 and carton-box experiment recomputed beside its values\n"
    "  bench [--json] [--smoke] [--spec FILE] [--variant V] [--flights N] [--campaign-flights N]\n"
    "      whole-flight and 1- and 2-thread campaign throughput (docs/performance.md)\n"
    "  version\n"
    "      print the version and git revision\n";

/// Subcommand table: add a line per command.
const std::pair<const char*, Command> kCommands[] = {
    {"fly", FlyCommand},
    {"run", RunCommand},
    {"validate", ValidateCommand},
    {"replay", ReplayCommand},
    {"merge", MergeCommand},
    {"gate", GateCommand},
    {"compare", CompareCommand},
    {"report", ReportCommand},
    {"world", WorldCommand},
    {"tune", TuneCommand},
    {"paper", PaperCommand},
    {"bench", BenchCommand},
};

int Main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "help" || all[0] == "--help" || all[0] == "-h") {
    std::cout << kUsage;
    return all.empty() ? kExitUsage : 0;
  }
  const std::string& command = all[0];
  const std::vector<std::string> arguments(all.begin() + 1, all.end());
  try {
    for (const auto& [name, run] : kCommands) {
      if (command == name) return run(arguments);
    }
    if (command == "version" || command == "--version") {
      std::cout << "ridgeline " << campaigns::kVersion << " (" << campaigns::kGitRevision << ")\n";
      return 0;
    }
    throw UsageError("unknown command \"" + command + "\"");
  } catch (const UsageError& error) {
    std::cerr << "ridgeline: " << error.what() << "\n\n" << kUsage;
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
  return ridgeline::cli::Main(argc, argv);
}
