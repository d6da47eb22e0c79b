// libFuzzer harness: a campaign spec file -> LoadCampaignSpec (JSON, every
// section's VisitFields reader and Validate()), then what `ridgeline run`
// does next with an accepted spec: the resolved JSON, flight 0's drawn
// dispersions and PrepareFlight for every variant. The scratch directory
// holds tests/campaigns/data/headings.csv, so csv dispersions can draw.
// Contract checked: refusal only by SpecError (or the documented
// std::runtime_error of a failing draw); no crash, leak or UB.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "campaigns/campaign_spec.h"
#include "campaigns/spec_json.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::filesystem::copy_file(RIDGELINE_SOURCE_DIR "/tests/campaigns/data/headings.csv",
                             ridgeline::fuzz::ScratchDirectory() / "headings.csv",
                             std::filesystem::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridgeline::campaigns;
  static const std::string path = (ridgeline::fuzz::ScratchDirectory() / "spec.json").string();
  ridgeline::fuzz::WriteBytes(path, data, size);
  CampaignSpec spec;
  try {
    spec = LoadCampaignSpec(path);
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
