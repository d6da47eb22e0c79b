// libFuzzer harness: flight record file text through both record readers:
// campaigns::ParseRecord (JSON and checksum; resume, merge, replay) and
// results::FlightRowFromRecord (the row LoadFlightTable makes of any JSON
// record, checksum or not; gate, compare, report).
// Contract checked: refusal only by RecordError / InputError; an accepted
// record re-sealed and re-parsed is accepted again and equal (round trip),
// and so is the JSON results::FlightRecord writes of an accepted record.
#include <cstddef>
#include <cstdint>
#include <string>

#include "campaigns/record_store.h"
#include "results/flight_record.h"
#include "results/flight_table_loader.h"
#include "results/json_input.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ridgeline;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json record = campaigns::ParseRecord(text, "flights/pid/000000.json");
    const nlohmann::json again =
        campaigns::ParseRecord(campaigns::RecordFileText(campaigns::SealRecord(record)), "resealed");
    fuzz::Check(again == record);
  } catch (const campaigns::RecordError&) {
  }
  nlohmann::json document;
  try {
    document = results::ParseJson(text);  // the reader LoadFlightTable uses
  } catch (const results::JsonInputError&) {
    return 0;
  }
  try {
    const results::FlightRow row = results::FlightRowFromRecord(document, "flights/pid/000000.json", {});
    fuzz::Check(row.metrics.count("events") == 1 && row.failures.count("crash") == 1);
    const results::FlightRecord record = results::FlightRecord::FromJson(document, "flights/pid/000000.json");
    const nlohmann::json written = record.ToJson();
    fuzz::Check(results::FlightRecord::FromJson(written, "rewritten").ToJson() == written);
  } catch (const results::InputError&) {
  }
  return 0;
}
