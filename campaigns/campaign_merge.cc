#include "campaigns/campaign_merge.h"

#include <filesystem>
#include <map>

#include "campaigns/atomic_file.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/directory_lock.h"
#include "campaigns/input_files.h"
#include "campaigns/record_store.h"
#include "results/flight_record.h"

namespace ridgeline::campaigns {
namespace fs = std::filesystem;

MergeSummary MergeShards(const std::vector<std::string>& shards, const std::string& output, bool force) {
  if (shards.empty()) throw MergeError("merge needs at least one shard directory");
  std::vector<RecordStore> stores;
  std::vector<std::string> problems;
  for (const std::string& directory : shards) {
    try {
      stores.emplace_back(directory);
    } catch (const RecordError& error) {
      problems.emplace_back(error.what());
    }
  }
  if (!problems.empty()) {
    std::string message;
    for (const std::string& problem : problems) message += problem + "\n";
    throw MergeError(message);
  }
  auto unsharded = [](nlohmann::json manifest) {
    manifest.erase("shard");
    manifest.erase(results::kManifestChecksumKey);
    return manifest;
  };
  const nlohmann::json reference = unsharded(stores[0].manifest());
  if (reference.contains("dry_run")) problems.push_back(shards[0] + ": is a --dry-run directory (no flights)");
  for (std::size_t i = 1; i < stores.size(); ++i) {
    const nlohmann::json other = unsharded(stores[i].manifest());
    if (other != reference) {
      std::string keys;
      for (const auto& [key, value] : reference.items()) {
        if (!other.contains(key) || other[key] != value) keys += (keys.empty() ? "" : ", ") + key;
      }
      problems.push_back(shards[i] + ": a different campaign from " + shards[0] + " (manifests differ in: " + keys +
                         ")");
      for (const std::string& change : ChangedInputs(reference.value("inputs", nlohmann::json::array()),
                                                     InputsFromJson(other.value("inputs", nlohmann::json::array())))) {
        problems.push_back(shards[i] + ": " + change + " (its run read a different file from " + shards[0] + "'s)");
      }
    }
  }
  if (!problems.empty()) {
    std::string message;
    for (const std::string& problem : problems) message += problem + "\n";
    throw MergeError(message);
  }
  // Where each (variant, flight) is: exactly one shard must hold it.
  const int flights = stores[0].flights_per_variant();
  std::vector<std::string> missing, duplicated;
  std::vector<std::vector<int>> owner(stores[0].variants().size(),
                                      std::vector<int>(static_cast<std::size_t>(flights), -1));
  for (std::size_t v = 0; v < stores[0].variants().size(); ++v) {
    const std::string& variant = stores[0].variants()[v];
    for (int flight = 0; flight < flights; ++flight) {
      std::string holders;
      int count = 0;
      for (std::size_t s = 0; s < stores.size(); ++s) {
        if (stores[s].Has(variant, flight)) {
          ++count;
          owner[v][static_cast<std::size_t>(flight)] = static_cast<int>(s);
          holders += (holders.empty() ? "" : ", ") + shards[s];
        }
      }
      const std::string name = variant + "/" + std::to_string(flight);
      if (count == 0) missing.push_back(name);
      if (count > 1) duplicated.push_back(name + " (in " + holders + ")");
    }
  }
  if (!missing.empty() || !duplicated.empty()) {
    std::string message;
    auto list = [&](const char* what, const std::vector<std::string>& items) {
      if (items.empty()) return;
      message += std::to_string(items.size()) + " flight(s) " + what + ":";
      for (std::size_t i = 0; i < items.size() && i < 50; ++i) message += " " + items[i];
      if (items.size() > 50) message += " ...";
      message += "\n";
    };
    list("missing", missing);
    list("present twice", duplicated);
    throw MergeError(message);
  }
  // Verify every record before writing anything.
  for (std::size_t v = 0; v < stores[0].variants().size(); ++v) {
    for (int flight = 0; flight < flights; ++flight) {
      const RecordStore& store = stores[static_cast<std::size_t>(owner[v][static_cast<std::size_t>(flight)])];
      try {
        store.Read(stores[0].variants()[v], flight);
      } catch (const RecordError& error) {
        problems.emplace_back(error.what());
      }
    }
  }
  if (!problems.empty()) {
    std::string message;
    for (const std::string& problem : problems) message += problem + "\n";
    throw MergeError(message);
  }
  const fs::path root(output);
  std::error_code error;
  CreateOutputDirectory(root);
  const DirectoryLock lock(root);
  if (!IsEmptyApartFromLock(root) && !force) {
    throw MergeError(root.string() + ": output directory is not empty (use --force to overwrite)");
  }
  if (force) {
    fs::remove_all(root / "flights", error);
    fs::remove(root / "summary.json", error);
  }
  for (const std::string& variant : stores[0].variants()) {
    fs::create_directories(root / "flights" / variant, error);
    if (error) throw MergeError((root / "flights" / variant).string() + ": cannot create: " + error.message());
  }
  WriteFileAtomically((root / "manifest.json").string(), SealManifest(reference).dump(2) + "\n");
  MergeSummary summary;
  summary.directories = static_cast<int>(stores.size());
  for (std::size_t v = 0; v < stores[0].variants().size(); ++v) {
    const std::string& variant = stores[0].variants()[v];
    for (int flight = 0; flight < flights; ++flight) {
      const RecordStore& store = stores[static_cast<std::size_t>(owner[v][static_cast<std::size_t>(flight)])];
      WriteFileAtomically(results::RecordPath(root, variant, flight).string(),
                          ReadWholeFile(results::RecordPath(store.directory(), variant, flight)));
      ++summary.records;
    }
  }
  WriteFileAtomically((root / "summary.json").string(), SummariseDirectory(root.string()).dump(2) + "\n");
  return summary;
}

}  // namespace ridgeline::campaigns
