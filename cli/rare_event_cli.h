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
