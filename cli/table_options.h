#pragma once
/// @file
/// The options shared by the commands that read a campaign's flight table
/// (gate, report): `--floor M` overrides the records' floor clearance.

#include "cli/command_line.h"
#include "results/flight_table_loader.h"

namespace ridgeline::cli {

/// Flight-table options from `line`. @throws UsageError for a malformed --floor.
inline results::FlightTableOptions TableOptions(const CommandLine& line) {
  results::FlightTableOptions options;
  if (const auto floor = line.Real("floor")) {
    options.floor_clearance_m = *floor;
    options.floor_given = true;
  }
  return options;
}

}  // namespace ridgeline::cli
