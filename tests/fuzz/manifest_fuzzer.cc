// libFuzzer harness: a campaign directory whose manifest.json is the input
// and which holds valid sealed records of flight 0 of variants "pid" and "cascade". Runs the
// two manifest readers: campaigns::RecordStore (resume, merge, replay) and
// results::LoadFlightTable / LoadCampaignGates (gate, compare, report).
// Contract checked: refusal only by RecordError / InputError; no crash, UB.
// The harness walks a manifest's flights only when it claims at most 64 per
// variant: a real manifest may claim 10,000,000, which is a long loop, not a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "campaigns/record_store.h"
#include "results/flight_record.h"
#include "results/flight_table_loader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

const std::filesystem::path& CampaignDirectory() {
  static const std::filesystem::path directory = [] {
    std::filesystem::path path = ridgeline::fuzz::ScratchDirectory() / "campaign";
    for (const char* variant : {"pid", "cascade"}) {
      std::filesystem::create_directories(path / "flights" / variant);
      const nlohmann::json record = {
          {"variant", variant},
          {"flight", 0},
          {"seed", 7},
          {"world_hash", "fnv1a64:0000000000000001"},
          {"parameters", {{"mission.speed_mps", 0.5}}},
          {"result",
           {{"outcome", "completed"},
            {"min_clearance_m", 1.5},
            {"time_below_floor_s", 0.0},
            {"events",
             {{{"kind", "step_up"}, {"settled", true}, {"adjustment_time_s", 0.6}, {"overshoot_m", 0.02}}}}}}};
      std::ofstream(ridgeline::results::RecordPath(path, variant, 0))
          << ridgeline::campaigns::RecordFileText(ridgeline::campaigns::SealRecord(record));
    }
    return path;
  }();
  return directory;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridgeline;
  const std::filesystem::path& directory = CampaignDirectory();
  fuzz::WriteBytes(directory / "manifest.json", data, size);
  try {
    const campaigns::RecordStore store(directory);
    fuzz::Check(store.shard_count() >= 1 && store.shard_index() >= 0 && store.shard_index() < store.shard_count());
    if (store.flights_per_variant() <= 64 && store.variants().size() <= 8) {
      int visited = 0;
      store.ForEach([&](const results::FlightRecord& record) { visited += record.flight == 0 ? 1 : 0; });
      const auto missing = store.Missing();
      fuzz::Check(missing.size() <= store.variants().size() * 64u);
    }
  } catch (const campaigns::RecordError&) {
  }
  try {
    const results::FlightTable table = results::LoadFlightTable(directory.string());
    fuzz::Check(!table.variants.empty());
  } catch (const results::InputError&) {
  }
  try {
    (void)results::LoadCampaignGates(directory.string());
  } catch (const results::InputError&) {
  }
  return 0;
}
