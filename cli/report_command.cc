#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "campaigns/atomic_file.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/directory_lock.h"
#include "campaigns/input_files.h"
#include "cli/campaign_gates.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/flight_outputs.h"
#include "cli/output_guard.h"
#include "cli/table_options.h"
#include "results/campaign_statistics.h"
#include "results/flight_table_loader.h"
#include "results/gates.h"
#include "results/paired_comparison.h"
#include "results/report_html.h"
#include "sim/flight_simulation.h"

#ifndef RIDGELINE_REPORT_ASSETS_DIR
#define RIDGELINE_REPORT_ASSETS_DIR ""
#endif

namespace ridgeline::cli {
namespace {

/// The `count` worst flights of `variant`: crashed or diverged first, then by
/// lowest minimum clearance.
std::vector<const results::FlightRow*> WorstFlights(const results::FlightTable& table, const std::string& variant,
                                                    std::size_t count) {
  std::vector<const results::FlightRow*> rows = table.RowsOf(variant);
  auto clearance = [](const results::FlightRow* row) {
    const auto found = row->metrics.find("min_clearance_m");
    return found == row->metrics.end() || !std::isfinite(found->second) ? -1e300 : found->second;
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const results::FlightRow* a, const results::FlightRow* b) {
    const bool a_failed = a->outcome != results::FlightOutcome::kCompleted;
    const bool b_failed = b->outcome != results::FlightOutcome::kCompleted;
    if (a_failed != b_failed) return a_failed;
    return clearance(a) < clearance(b);
  });
  rows.resize(std::min(count, rows.size()));
  return rows;
}

}  // namespace

namespace {

constexpr OptionSpec kReportOptions[] = {
    {"out", "DIR", "report directory (default DIR/report)"},
    {"gates", "FILE", "gates file (default: the spec's gates in DIR/manifest.json)"},
    {"worst", "N", "worst flights per variant re-flown for their traces [-] in [0, 50] (default 2)"},
    {"points", "N", "trace points per worst flight [-] in [10, 100000] (default 600)"},
    {"assets", "DIR", "charting libraries to inline (default: the build's results/report assets)"},
    {"floor", "M", "floor clearance [m] that counts as a crash, instead of the records'"},
    {"ulog", nullptr, "also write each worst flight as a PX4 ULog: OUT/ulog/<variant>-flight-<K>.ulg"},
    {"force", nullptr, "overwrite a non-empty report directory"},
};

}  // namespace

const CommandSpec kReportSpec{
    "report", "DIR [options]",
    "Write summary.json, flights.csv and a self-contained, offline report.html of a campaign.", kReportOptions,
    "ridgeline report out/carton_box --worst 3"};

int ReportCommand(const std::vector<std::string>& arguments) {
  const CommandLine line(arguments, kReportSpec);
  if (line.positionals().size() != 1) throw UsageError("report needs exactly one campaign DIR");
  const std::string directory = line.positionals()[0];
  const std::string out = line.Value("out").value_or(directory + "/report");
  const auto worst = static_cast<std::size_t>(line.Integer("worst", 2, 0, 50));
  const auto points = static_cast<std::size_t>(line.Integer("points", 600, 10, 100000));
  std::string assets_directory = RIDGELINE_REPORT_ASSETS_DIR;
  if (const char* environment = std::getenv("RIDGELINE_REPORT_ASSETS")) assets_directory = environment;
  if (const auto assets = line.Value("assets")) assets_directory = *assets;
  if (const std::string problem = ExistingDirectoryProblem(out, line.Has("force")); !problem.empty()) {
    std::cerr << "ridgeline: " << problem << "\n";
    return kExitCannotCreate;
  }
  try {
    const results::FlightTableOptions options = TableOptions(line);
    const results::ReportAssets assets = results::LoadReportAssets(assets_directory);
    const results::FlightTable table = results::LoadFlightTable(directory, options);
    const results::CampaignStatistics statistics = results::ComputeCampaignStatistics(table);

    const CampaignGates gates = EvaluateCampaignGates(directory, table, line.Value("gates"));
    nlohmann::json gate_results;
    if (gates.any) gate_results = results::ToJson(gates.results);
    nlohmann::json comparisons;
    if (table.variants.size() > 1) {
      comparisons = results::ToJson(results::CompareVariants(table, table.variants.front()));
    }

    // Re-fly the worst flights for their traces (streams of (seed, flight)).
    nlohmann::json traces = nlohmann::json::array();
    std::vector<std::pair<std::string, std::string>> ulogs;  // file name in OUT/ulog, content
    if (worst > 0) {
      const nlohmann::json manifest = results::LoadCampaignManifest(directory);
      const campaigns::CampaignSpec spec =
          campaigns::ParseCampaignSpec(manifest.at("spec"), directory + "/manifest.json /spec");
      campaigns::RefuseChangedInputs(manifest, spec.inputs, directory + "/manifest.json");
      for (const std::string& variant_name : table.variants) {
        const campaigns::VariantSpec* variant = spec.FindVariant(variant_name);
        if (variant == nullptr) throw results::InputError(directory + ": variant " + variant_name + " not in the spec");
        for (const results::FlightRow* row : WorstFlights(table, variant_name, worst)) {
          // The flight's own drawn dispersions, as `run` flew it.
          const int index = static_cast<int>(row->flight);  // < CampaignSpec::kMaxFlights
          const campaigns::FlightSetup setup =
              campaigns::PrepareFlight(spec, *variant, index, campaigns::DrawParameters(spec, index));
          if (!setup.problems.empty()) continue;  // recorded as an infrastructure error: nothing to trace
          sim::TraceCollector collector;
          std::ostringstream ulog;
          sim::FlightUlogSink ulog_sink(ulog, FlightUlogInfo(variant_name));
          sim::FlightStepSinks sinks({&collector, line.Has("ulog") ? &ulog_sink : nullptr});
          sim::FlightOptions flight_options;
          flight_options.step_sink = &sinks;
          sim::FlyFlight(setup.scenario, {table.seed, static_cast<std::uint64_t>(row->flight)}, nullptr,
                         flight_options);
          const results::FlightTrace& trace = collector.trace;
          if (line.Has("ulog")) {
            ulogs.emplace_back(variant_name + "-flight-" + std::to_string(row->flight) + ".ulg", ulog.str());
          }
          const auto clearance = row->metrics.find("min_clearance_m");
          std::string reason = results::OutcomeName(row->outcome);
          if (clearance != row->metrics.end() && std::isfinite(clearance->second)) {
            reason += ", minimum clearance " + std::to_string(clearance->second) + " m";
          }
          traces.push_back({{"variant", variant_name},
                            {"flight", row->flight},
                            {"reason", reason},
                            {"samples", results::TraceForReport(trace, points)}});
        }
      }
    }

    nlohmann::json summary = results::ToJson(statistics);
    summary["gates"] = gate_results;
    summary["comparisons"] = comparisons;
    nlohmann::json data = results::ReportData(table, statistics, gate_results, comparisons, traces);
    data["stop"] = CampaignStopText(directory);
    // The sensitivity analysis of the directory, when `ridgeline sensitivity` wrote one.
    if (const std::string sensitivity = directory + "/sensitivity.json"; std::filesystem::exists(sensitivity)) {
      data["sensitivity"] = results::CheckSensitivityForReport(results::ReadJsonFile(sensitivity), sensitivity);
    }
    try {
      std::filesystem::create_directories(out);
      const campaigns::DirectoryLock lock(out);
      campaigns::WriteFileAtomically(out + "/summary.json", summary.dump(2) + "\n");
      campaigns::WriteFileAtomically(out + "/flights.csv", results::FlightsCsv(table));
      campaigns::WriteFileAtomically(out + "/report.html", results::BuildReportHtml(data, assets));
      if (!ulogs.empty()) std::filesystem::create_directories(out + "/ulog");
      for (const auto& [name, content] : ulogs) campaigns::WriteFileAtomically(out + "/ulog/" + name, content);
    } catch (const std::exception& error) {
      std::cerr << "ridgeline: " << error.what() << "\n";
      return kExitCannotCreate;
    }
    std::cout << "report of " << table.campaign << " (" << table.rows.size() << " flights, " << traces.size()
              << " traces): " << out << "/report.html, flights.csv, summary.json";
    if (!ulogs.empty()) std::cout << ", ulog/ (" << ulogs.size() << " ULog files)";
    std::cout << "\n";
    if (const nlohmann::json manifest = results::LoadCampaignManifest(directory);
        manifest.is_object() && manifest.contains("rare_event")) {
      std::cout << "note: a rare-event run's flights are drawn from its proposal, not the spec's law: their "
                   "statistics are not the spec's; its estimate is "
                << directory << "/estimate.json\n";
    }
  } catch (const results::InputError& error) {
    std::cerr << "ridgeline: input refused:\n" << error.what() << "\n";
    return kExitInput;
  }
  return 0;
}

}  // namespace ridgeline::cli
