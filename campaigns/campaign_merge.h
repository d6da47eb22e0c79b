#pragma once
/// @file
/// Merging the output directories of a sharded campaign into one that is
/// byte-identical to an unsharded run's.

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ridgeline::campaigns {

/// A merge refused before anything was written; what() lists every problem.
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MergeSummary {
  int directories = 0;  ///< Shard directories read.
  int records = 0;      ///< Records copied.
};

/// Merges `shards` into `output` (created; must be absent or empty unless
/// `force`). Every shard must hold the same campaign (manifests equal apart
/// from "shard"), and every (variant, flight) must be present exactly once.
/// Records are verified (checksum) and copied byte for byte; manifest.json
/// (without "shard") and summary.json are written as an unsharded run would.
/// @throws MergeError listing different specs, missing and duplicated flights,
///         or corrupt records; nothing is written then.
MergeSummary MergeShards(const std::vector<std::string>& shards, const std::string& output, bool force);

}  // namespace ridgeline::campaigns
