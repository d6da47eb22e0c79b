#pragma once
/// @file
/// A campaign spec file: name, seed, flight count, base scenario, variants.
///
/// Format (docs/campaign-spec.md):
///   { "name": "carton_box", "seed": 20210201, "flights": 10,
///     "scenario": { "world": {...}, "mission": {...}, ... },
///     "variants": { "pid": {"gnc.height.controller": "pid"}, "cascade": {...} } }
/// A variant overrides values of the resolved scenario (every field, defaults
/// filled in) by dotted path; the path must exist and the new value must
/// have the same JSON type. Without "variants" the campaign has one variant,
/// "baseline", with no overrides.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/scenario_spec.h"

namespace ridgeline::campaigns {

/// One named variant, resolved.
struct VariantSpec {
  std::string name;             ///< Variant name (a safe file name: [A-Za-z0-9_.-]+).
  nlohmann::json overrides;     ///< The variant's dotted-path overrides as written.
  nlohmann::json scenario_json; ///< Resolved scenario with the overrides applied.
  ScenarioSpec scenario;        ///< Parsed and validated scenario_json.
};

struct CampaignSpec {
  std::string source;            ///< File the spec came from (for messages).
  std::string name;              ///< Campaign name.
  std::uint64_t seed = 0;        ///< Campaign seed: every random stream derives from it.
  int flights = 0;               ///< Flights per variant, 1..kMaxFlights.
  nlohmann::json scenario_json;  ///< Resolved base scenario (all defaults filled in).
  std::vector<VariantSpec> variants;  ///< In name order.
  nlohmann::json gates;          ///< Raw "gates" (format: docs/statistics.md#gates), null when absent.

  static constexpr int kMaxFlights = 10'000'000;

  /// Variant called `name`, or nullptr.
  const VariantSpec* FindVariant(const std::string& name) const;
  /// The resolved spec as JSON (what a manifest records).
  nlohmann::json ToResolvedJson() const;
};

/// Reads and validates the spec file at `path`.
/// @throws SpecError listing every problem (unreadable file, bad JSON, missing
///         or unknown field, wrong type, value out of range), each naming the
///         file and the JSON path.
CampaignSpec LoadCampaignSpec(const std::string& path);

/// Same, from already parsed JSON; `source` names it in messages.
CampaignSpec ParseCampaignSpec(const nlohmann::json& document, const std::string& source);

}  // namespace ridgeline::campaigns
