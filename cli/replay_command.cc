#include "cli/commands.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include "campaigns/flight_replay.h"
#include "campaigns/record_store.h"
#include "cli/command_line.h"
#include "cli/output_guard.h"

namespace ridgeline::cli {

namespace {

constexpr OptionSpec kReplayOptions[] = {
    {"variant", "V", "variant of the recorded flight (required)"},
    {"flight", "K", "flight index [-] (required)"},
    {"trace", "FILE.csv", "write the replayed trace, one row per physics step, as CSV"},
    {"json", nullptr, "print the replayed record as JSON"},
    {"force", nullptr, "overwrite an existing --trace file"},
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
  if (trace_path) {
    const std::string problem = ExistingFileProblem(*trace_path, line.Has("force"));
    if (!problem.empty()) {
      std::cerr << "ridgeline: " << problem << "\n";
      return kExitCannotCreate;
    }
  }
  results::FlightTrace trace;
  campaigns::ReplayResult result;
  try {
    result = campaigns::ReplayFlight(line.positionals()[0], *variant, flight, trace_path ? &trace : nullptr);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  } catch (const campaigns::RecordError& error) {
    std::cerr << "ridgeline: input refused:\n" << error.what() << "\n";
    return kExitInput;
  }
  if (trace_path) {
    std::ostringstream csv;
    results::WriteTraceCsv(trace, csv);
    if (const int status = WriteOutputFile(*trace_path, csv.str(), line.Has("force")); status != 0) return status;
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
  return kExitGateFailed;
}

}  // namespace ridgeline::cli
