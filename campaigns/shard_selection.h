#pragma once
/// @file
/// Which shard a process flies: from `--shard I/N` or the scheduler's
/// environment.
///
/// Environment (first match wins, only when --shard is absent):
///   SLURM_ARRAY_TASK_ID + SLURM_ARRAY_TASK_COUNT  (index made 0-based with SLURM_ARRAY_TASK_MIN)
///   JOB_COMPLETION_INDEX (Kubernetes Indexed Job) + the count from --shard-count
///   AWS_BATCH_JOB_ARRAY_INDEX (AWS Batch array job) + the count from --shard-count

#include <functional>
#include <optional>
#include <string>

#include "campaigns/campaign_runner.h"

namespace ridgeline::campaigns {

/// Parses "I/N" (0 <= I < N). @throws std::invalid_argument naming the text.
ShardSpec ParseShard(const std::string& text);

/// The shard from `--shard` (`shard_option`), else from the environment read
/// through `environment` (name -> value or nullopt), with `shard_count`
/// (--shard-count, 0 if absent) for schedulers that do not export a count.
/// Unsharded (0/1) when nothing applies.
/// @throws std::invalid_argument for malformed or inconsistent values.
ShardSpec SelectShard(const std::optional<std::string>& shard_option, int shard_count,
                      const std::function<std::optional<std::string>(const std::string&)>& environment);

/// `std::getenv` as an environment function for SelectShard.
std::optional<std::string> ProcessEnvironment(const std::string& name);

}  // namespace ridgeline::campaigns
