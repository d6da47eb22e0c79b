#include "cli/commands.h"

#include <fstream>
#include <iostream>
#include <memory>

#include "campaigns/campaign_runner.h"
#include "campaigns/flight_replay.h"
#include "campaigns/record_store.h"
#include "cli/command_line.h"
#include "cli/flight_outputs.h"
#include "cli/output_guard.h"

namespace ridgeline::cli {

namespace {

constexpr OptionSpec kReplayOptions[] = {
    {"variant", "V", "variant of the recorded flight (required)"},
    {"flight", "K", "flight index [-] (required)"},
    {"trace", "FILE.csv", "write the replayed trace, one row per physics step, as CSV"},
    {"ulog", "FILE.ulg", "write the replayed flight as a PX4 ULog (topics: docs/metrics.md)"},
    {"json", nullptr, "print the replayed record as JSON"},
    {"force", nullptr, "overwrite an existing --trace or --ulog file"},
};

}  // namespace

const CommandSpec kReplaySpec{
    "replay", "DIR --variant V --flight K [options]",
    "Re-fly one recorded flight and check it reproduces its record bit for bit (exit 1 if it differs).", kReplayOptions,
    "ridgeline replay out/carton_box --variant cascade --flight 3"};

int ReplayCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kReplaySpec);
  if (line.positionals().size() != 1) throw UsageError("replay takes exactly one campaign DIR");
  const auto variant = line.Value("variant");
  if (!variant) throw UsageError("replay needs --variant V");
  if (!line.Value("flight")) throw UsageError("replay needs --flight K");
  const int flight = static_cast<int>(line.Integer("flight", 0, 0, 1'000'000'000));
  const auto trace_path = line.Value("trace");
  const auto ulog_path = line.Value("ulog");
  if (const std::string problem = FlightOutputs::Problem(trace_path, ulog_path, line.Has("force")); !problem.empty()) {
    std::cerr << "ridgeline: " << problem << "\n";
    return kExitCannotCreate;
  }
  campaigns::ReplayResult result;
  std::unique_ptr<FlightOutputs> outputs;
  try {
    outputs = std::make_unique<FlightOutputs>(trace_path, ulog_path, FlightUlogInfo(*variant));
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  try {
    result = campaigns::ReplayFlight(line.positionals()[0], *variant, flight, outputs->sink());
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  } catch (const campaigns::RecordError& error) {
    std::cerr << "ridgeline: input refused:\n" << error.what() << "\n";
    return kExitInput;
  }
  try {
    outputs->Commit();
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  if (line.Has("json")) std::cout << result.replayed.dump(2) << "\n";
  if (result.identical) {
    std::cout << "replay of " << *variant << " flight " << flight << ": identical to the record ("
              << result.recorded["record_checksum"].get<std::string>() << ")\n";
    return 0;
  }
  std::cout << "replay of " << *variant << " flight " << flight << ": DIFFERS from the record at:";
  for (const std::string& path : result.differences) std::cout << " " << path;
  std::cout << "\n";
  if (result.recorded_format != campaigns::kRecordFormat) {
    std::cout << "the record is of format " << result.recorded_format << "; this build flies "
              << campaigns::kRecordFormat << ", whose physics or metrics differ (docs/campaigns.md)\n";
  }
  return kExitGateFailed;
}

}  // namespace ridgeline::cli
