#pragma once
/// @file
/// What `ridgeline estimate` and `ridgeline search` share: their options,
/// the run, and the printed result (campaigns/rare_event_run.h).

#include <optional>
#include <string>
#include <vector>

#include "campaigns/rare_event_run.h"
#include "cli/command_line.h"

namespace ridgeline::cli {

/// The shard options of `estimate` and `search` (with kShardCountOption).
inline constexpr OptionSpec kRareEventShardOption{
    "shard", "I/N",
    "fly shard I of N [-] (0 <= I < N) of every batch into the DIR the shards share; each writes the same result"};
inline constexpr OptionSpec kShardWaitOption{
    "shard-wait", "S",
    "with --shard: after S s [s] without a new record of the other shards, fly their missing flights here "
    "(default 600)"};

/// Parses `line` (SPEC, --variant, --requirement, --out, --budget, --batch,
/// --threads, --resume, --force, --no-progress; --target-cov and
/// --confidence when the command defines them) for a run of `method`, runs it
/// (a search with `reference`, an estimate directory, also compares its
/// flights to the first failure with the 1/P of that estimate), prints the result and returns the exit code (0 done,
/// 65 input refused, 73 output unusable, 130 interrupted).
/// @throws UsageError for a missing or malformed option.
int RunRareEventCommand(const CommandLine& line, const char* command, campaigns::RareEventMethod method,
                        const std::optional<std::string>& reference);

}  // namespace ridgeline::cli
