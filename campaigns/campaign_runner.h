#pragma once
/// @file
/// Flies every (variant, flight) of a campaign in parallel on TBB.
///
/// Output directory layout:
///   manifest.json                  resolved spec, seed, counts, version, git revision
///   flights/<variant>/<index>.json one record per flight (index zero-padded to 6)
///   summary.json                   per-variant aggregates
/// Every file is written atomically (campaigns/atomic_file.h). Flight k of
/// every variant uses the streams of (campaign seed, k), so variants fly the
/// same noise (common random numbers) and no result depends on the thread
/// count or completion order.

#include <string>
#include <vector>

#include "campaigns/campaign_spec.h"

namespace ridgeline::campaigns {

struct RunOptions {
  std::string output_directory;        ///< Created if missing; must be empty unless `force`.
  int threads = 0;                     ///< Worker threads; 0 = all cores.
  int flights = 0;                     ///< Flights per variant; 0 = the spec's count.
  std::vector<std::string> variants;   ///< Variants to fly; empty = all.
  bool force = false;                  ///< Allow a non-empty output directory.
};

struct CampaignRunSummary {
  int flights_per_variant = 0;
  int variants = 0;
  int flights_flown = 0;   ///< Records written.
  int crashed = 0;
  int diverged = 0;
  nlohmann::json summary;  ///< Content of summary.json.
};

/// Runs the campaign.
/// @throws std::invalid_argument for an unknown variant or a bad option;
///         std::runtime_error when the output directory is unusable. Both are
///         raised before any file is written.
CampaignRunSummary RunCampaign(const CampaignSpec& spec, const RunOptions& options);

/// Record JSON of flight `index` of `variant` (what flights/<variant>/<index>.json holds).
nlohmann::json FlightRecord(const CampaignSpec& spec, const VariantSpec& variant, int index);

/// Aggregates the records of one variant (in flight order) for summary.json.
nlohmann::json SummariseVariant(const std::vector<nlohmann::json>& records);

}  // namespace ridgeline::campaigns
