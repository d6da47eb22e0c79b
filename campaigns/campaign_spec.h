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

#include "campaigns/campaign_limits.h"
#include "campaigns/dispersion.h"
#include "campaigns/input_files.h"
#include "campaigns/sampling_design.h"
#include "core/spec_limits.h"
#include "sim/scenario_spec.h"

namespace ridgeline::campaigns {

/// One named variant, resolved.
struct VariantSpec {
  std::string name;              ///< Variant name (a safe file name: [A-Za-z0-9_.-]+).
  nlohmann::json overrides;      ///< The variant's dotted-path overrides as written.
  nlohmann::json scenario_json;  ///< Resolved scenario with the overrides applied.
  sim::ScenarioSpec scenario;    ///< Parsed and validated scenario_json.
};

struct CampaignSpec {
  std::string source;      ///< File the spec came from (for messages).
  std::string name;        ///< Campaign name.
  std::uint64_t seed = 0;  ///< Campaign seed: every random stream derives from it.
  int flights = 0;         ///< Flights per variant, 1..kMaxFlights.
  nlohmann::json
      scenario_json;  ///< Resolved base scenario: every default but those OptionalOmittedAtDefault leaves out.
  std::vector<VariantSpec> variants;           ///< In name order.
  std::vector<DispersionSpec> dispersions;     ///< In path order; drawn per flight.
  std::vector<CorrelationGroup> correlations;  ///< Jointly drawn groups of dispersions (optional).
  /// How the flights place the dispersions (campaigns/sampling_design.h);
  /// non-random designs are defined over `flights`, the declared count.
  SamplingDesign design = SamplingDesign::kRandom;
  nlohmann::json gates;           ///< "gates" as written (null if absent); read by the results code.
  std::vector<InputFile> inputs;  ///< Every file the spec names, read and hashed (campaigns/input_files.h).

  static constexpr int kMaxFlights = limits::kMaxFlights;  ///< campaigns/campaign_limits.h

  /// Variant called `name`, or nullptr.
  const VariantSpec* FindVariant(const std::string& name) const;
  /// The resolved spec as JSON (what a manifest records).
  nlohmann::json ToResolvedJson() const;
};

/// What one flight of one variant flies.
struct FlightSetup {
  nlohmann::json parameters = nlohmann::json::object();  ///< Drawn value per dispersion path.
  nlohmann::json scenario_json;                          ///< The variant's scenario with the drawn values applied.
  sim::ScenarioSpec scenario;                            ///< Parsed scenario_json (valid only if `problems` is empty).
  std::vector<std::string> problems;                     ///< Why the drawn scenario is invalid (empty = valid).
};

/// Draws every dispersion of flight `index` (the same for every variant):
/// each from its own stream (design random) or at the design's coordinates
/// (DesignCoordinates over spec.flights, DispersionsAtCoordinates).
/// @throws std::runtime_error if a draw fails (see DrawDispersion).
nlohmann::json DrawParameters(const CampaignSpec& spec, int index);

/// The scenario flight `index` of `variant` flies: `parameters` (from
/// DrawParameters) applied to the variant's resolved scenario, then parsed
/// and validated.
FlightSetup PrepareFlight(const CampaignSpec& spec, const VariantSpec& variant, int index,
                          const nlohmann::json& parameters);

/// Reads and validates the spec file at `path`. Every file it names (a
/// relative name resolves against the spec's folder) is read, hashed and
/// decoded on the corridor once, before any flight.
/// @throws SpecError listing every problem (unreadable file, bad JSON, missing
///         or unknown field, wrong type, value out of range, a named file
///         missing, unreadable, truncated or unusable), each naming the file
///         and the JSON path.
CampaignSpec LoadCampaignSpec(const std::string& path);

/// Same, from already parsed JSON; `source` names it in messages.
CampaignSpec ParseCampaignSpec(const nlohmann::json& document, const std::string& source);

}  // namespace ridgeline::campaigns
