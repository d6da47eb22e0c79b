#pragma once
/// @file
/// Writes synthetic campaign directories in today's record layout
/// (manifest.json + flights/<variant>/<index>.json, results/flight_record.h) for the
/// results tests.

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/flight_record.h"
#include "results/record_checksum.h"

namespace ridgeline::results::testing {

/// A fresh empty directory under the system temp directory.
inline std::string FreshDirectory(const std::string& name) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / ("ridgeline_results_" + name);
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

inline void WriteJson(const std::filesystem::path& path, const nlohmann::json& json) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << json.dump(2);
}

/// A flight's "result" with the given minimum clearance, outcome and events.
inline nlohmann::json Result(double min_clearance_m, const std::string& outcome, const nlohmann::json& events) {
  return {{"outcome", outcome},
          {"crashed", outcome == "crashed"},
          {"flown_s", 18.0},
          {"crash",
           outcome == "crashed" ? nlohmann::json{{"t_s", 3.0}, {"position_m", {1.0, 0.0, 0.1}}} : nlohmann::json()},
          {"events", events},
          {"min_clearance_m", min_clearance_m},
          {"rms_tracking_error_m", 0.1},
          {"max_tracking_error_m", 0.5},
          {"motor_saturation_time_s", 0.0},
          {"estimator", {{"range_fused", 7000}, {"range_rejected", 2}}}};
}

/// Writes a campaign of `flights` flights per variant; `result(variant, k)` gives each result.
/// Manifest and records are sealed with their checksums, as `ridgeline run` writes them.
inline void WriteCampaign(const std::string& directory, const std::vector<std::string>& variants, int flights,
                          std::uint64_t seed, const std::function<nlohmann::json(const std::string&, int)>& result,
                          const nlohmann::json& spec = {{"name", "synthetic"}}) {
  WriteJson(std::filesystem::path(directory) / "manifest.json", Seal({{"campaign", "synthetic"},
                                                                      {"seed", seed},
                                                                      {"flights_per_variant", flights},
                                                                      {"variants", variants},
                                                                      {"spec", spec}},
                                                                     kManifestChecksumKey));
  for (const std::string& variant : variants) {
    for (int k = 0; k < flights; ++k) {
      WriteJson(RecordPath(directory, variant, k), Seal({{"campaign", "synthetic"},
                                                         {"variant", variant},
                                                         {"flight", k},
                                                         {"seed", seed},
                                                         {"result", result(variant, k)}},
                                                        kRecordChecksumKey));
    }
  }
}

}  // namespace ridgeline::results::testing
