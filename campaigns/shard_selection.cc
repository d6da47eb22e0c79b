#include "campaigns/shard_selection.h"

#include <charconv>
#include <cstdlib>
#include <stdexcept>

namespace ridgeline::campaigns {
namespace {

int ParseCount(const std::string& text, const std::string& what) {
  int value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size() || value < 0) {
    throw std::invalid_argument(what + ": expected a non-negative integer, found \"" + text + "\"");
  }
  return value;
}

ShardSpec Checked(int index, int count, const std::string& source) {
  if (count < 1 || index < 0 || index >= count) {
    throw std::invalid_argument(source + ": shard index " + std::to_string(index) + " of " + std::to_string(count) +
                                " (expected 0 <= index < count)");
  }
  return ShardSpec{index, count};
}

}  // namespace

ShardSpec ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw std::invalid_argument("--shard expects I/N, found \"" + text + "\"");
  return Checked(ParseCount(text.substr(0, slash), "--shard"), ParseCount(text.substr(slash + 1), "--shard"),
                 "--shard " + text);
}

ShardSpec SelectShard(const std::optional<std::string>& shard_option, int shard_count,
                      const std::function<std::optional<std::string>(const std::string&)>& environment) {
  if (shard_option) return ParseShard(*shard_option);
  if (const auto task = environment("SLURM_ARRAY_TASK_ID")) {
    const auto count = environment("SLURM_ARRAY_TASK_COUNT");
    const int total = count ? ParseCount(*count, "SLURM_ARRAY_TASK_COUNT") : shard_count;
    const auto minimum = environment("SLURM_ARRAY_TASK_MIN");
    const int offset = minimum ? ParseCount(*minimum, "SLURM_ARRAY_TASK_MIN") : 0;
    return Checked(ParseCount(*task, "SLURM_ARRAY_TASK_ID") - offset, total, "SLURM_ARRAY_TASK_ID");
  }
  for (const char* name : {"JOB_COMPLETION_INDEX", "AWS_BATCH_JOB_ARRAY_INDEX"}) {
    if (const auto index = environment(name)) {
      if (shard_count < 1)
        throw std::invalid_argument(std::string(name) + " is set: give the shard count with --shard-count N");
      return Checked(ParseCount(*index, name), shard_count, name);
    }
  }
  if (shard_count > 1)
    throw std::invalid_argument("--shard-count needs --shard or a scheduler index in the environment");
  return ShardSpec{};
}

std::optional<std::string> ProcessEnvironment(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

}  // namespace ridgeline::campaigns
