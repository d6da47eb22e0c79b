// libFuzzer harness: campaign spec text -> JSON -> ParseCampaignSpec (every
// section's VisitFields reader and Validate()), then what `ridgeline run`
// does next with an accepted spec: the resolved JSON, flight 0's drawn
// dispersions and PrepareFlight for every variant.
// Contract checked: refusal only by SpecError (or the documented
// std::runtime_error of a failing draw); no crash, leak or UB.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "campaigns/campaign_spec.h"
#include "campaigns/spec_json.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridgeline::campaigns;
  const nlohmann::json document = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) return 0;
  CampaignSpec spec;
  try {
    spec = ParseCampaignSpec(document, "fuzz.json");
  } catch (const SpecError& error) {
    ridgeline::fuzz::Check(!error.messages().empty());
    return 0;
  }
  ridgeline::fuzz::Check(!spec.variants.empty());
  const nlohmann::json resolved = spec.ToResolvedJson();
  ridgeline::fuzz::Check(resolved.is_object());
  nlohmann::json parameters;
  try {
    parameters = DrawParameters(spec, 0);
  } catch (const std::runtime_error&) {
    return 0;  // documented: a draw that cannot be made is refused
  }
  for (const VariantSpec& variant : spec.variants) {
    const FlightSetup setup = PrepareFlight(spec, variant, 0, parameters);
    ridgeline::fuzz::Check(setup.scenario_json.is_object());
  }
  return 0;
}
