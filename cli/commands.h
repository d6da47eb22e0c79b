#pragma once
/// @file
/// The subcommands of the `ridgeline` tool. Each lives in its own
/// <name>_command.cc and is listed in ridgeline_main.cc's command table.
///
/// Exit codes (sysexits-style so CI can tell them apart): 0 success,
/// 1 a gate failed, 2 gates inconclusive, 64 usage error, 65 input refused
/// (bad spec or data), 70 internal error, 73 output cannot be created (or
/// the output directory is in use by another process), 130 interrupted.

#include <string>
#include <vector>

#include "campaigns/campaign_runner.h"
#include "cli/command_line.h"

namespace ridgeline::cli {

inline constexpr int kExitUsage = 64;
inline constexpr int kExitInput = 65;
inline constexpr int kExitInternal = 70;
inline constexpr int kExitCannotCreate = 73;
inline constexpr int kExitGateFailed = 1;     ///< Also: a replay that differs from its record.
inline constexpr int kExitInterrupted = 130;  ///< Run stopped by Ctrl-C / SIGTERM; --resume continues.

/// A subcommand: receives the arguments after its name, returns the exit
/// code. May throw UsageError (exit 64), campaigns::SpecError (exit 65) or
/// any std::exception (exit 70); ridgeline_main.cc maps them.
using Command = int (*)(const std::vector<std::string>& arguments);

int FlyCommand(const std::vector<std::string>& arguments);
int RunCommand(const std::vector<std::string>& arguments);
int ValidateCommand(const std::vector<std::string>& arguments);
int ReplayCommand(const std::vector<std::string>& arguments);
int MergeCommand(const std::vector<std::string>& arguments);
int GateCommand(const std::vector<std::string>& arguments);
int CompareCommand(const std::vector<std::string>& arguments);
int ReportCommand(const std::vector<std::string>& arguments);
int WorldCommand(const std::vector<std::string>& arguments);
int TuneCommand(const std::vector<std::string>& arguments);
int PaperCommand(const std::vector<std::string>& arguments);
int BenchCommand(const std::vector<std::string>& arguments);
int SensitivityCommand(const std::vector<std::string>& arguments);
int EstimateCommand(const std::vector<std::string>& arguments);
int SearchCommand(const std::vector<std::string>& arguments);

/// Each command's options and help (defined in its <name>_command.cc).
extern const CommandSpec kFlySpec;
extern const CommandSpec kRunSpec;
extern const CommandSpec kValidateSpec;
extern const CommandSpec kReplaySpec;
extern const CommandSpec kMergeSpec;
extern const CommandSpec kGateSpec;
extern const CommandSpec kCompareSpec;
extern const CommandSpec kReportSpec;
extern const CommandSpec kWorldSpec;
extern const CommandSpec kTuneSpec;
extern const CommandSpec kPaperSpec;
extern const CommandSpec kBenchSpec;
extern const CommandSpec kSensitivitySpec;
extern const CommandSpec kEstimateSpec;
extern const CommandSpec kSearchSpec;

/// The single SPEC positional of `command`. @throws UsageError otherwise.
std::string RequireOneSpec(const std::vector<std::string>& positionals, const char* command);
/// "a,b,,c" -> {"a", "b", "c"}.
std::vector<std::string> SplitComma(const std::string& text);

/// `--shard I/N`, else the scheduler's index with `--shard-count N`
/// (campaigns::SelectShard over the process environment); 0 of 1 when
/// neither applies. @throws UsageError for malformed or inconsistent values.
campaigns::ShardSpec ShardFromCommandLine(const CommandLine& line);

/// The `--shard-count` option of the commands that shard.
inline constexpr OptionSpec kShardCountOption{"shard-count", "N",
                                              "shards [-]; the index from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX"};

}  // namespace ridgeline::cli
