#pragma once
/// @file
/// Which gates judge a campaign directory, and how: a gates file given on the
/// command line (fixed-size tests), else the plan of an until-decided
/// campaign (its gates under their sequential tests, docs/statistics.md),
/// else the spec's gates in the manifest (fixed-size tests). Shared by `gate`
/// and `report`, so both give a directory the same verdicts.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "results/flight_table.h"
#include "results/gates.h"
#include "results/sequential_gates.h"

namespace ridgeline::cli {

/// The gates of one campaign directory, evaluated.
struct CampaignGates {
  std::vector<results::GateResult> results;               ///< One per gate and variant.
  std::vector<results::SequentialGateResult> sequential;  ///< The same, with their tests (until-decided only).
  std::string source;  ///< Where the gates were read ("FILE" or "DIR/manifest.json /...").
  bool any = false;    ///< False when no gates were found (no file, no plan, no spec gates).
};

/// Evaluates the gates of `directory` on `table` (see the file comment);
/// `gates_file` is the --gates FILE, when given.
/// @throws results::InputError naming the file and JSON path of a broken gates file or plan.
CampaignGates EvaluateCampaignGates(const std::string& directory, const results::FlightTable& table,
                                    const std::optional<std::string>& gates_file);

/// What stopped the campaign of `directory`: "until decided: <stop reason>
/// at N flights per variant (batches of B, cap C)" from an until-decided
/// summary.json; "a fixed number of flights" otherwise.
std::string CampaignStopText(const std::string& directory);

}  // namespace ridgeline::cli
