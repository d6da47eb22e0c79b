#include "cli/rare_event_cli.h"

#include <atomic>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "campaigns/campaign_spec.h"
#include "cli/commands.h"
#include "cli/stop_request.h"

namespace ridgeline::cli {
namespace {

std::string Short(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

std::string FlightText(const campaigns::RareEventFlight& flight) {
  std::string text = "flight " + std::to_string(flight.flight) + ": margin " + Short(flight.margin) + ", |z| " +
                     Short(flight.reliability_index);
  if (flight.log_density) text += ", log-density " + Short(*flight.log_density);
  return text;
}

}  // namespace

int RunRareEventCommand(const CommandLine& line, const char* command, campaigns::RareEventMethod method,
                        const std::optional<std::string>& reference) {
  const std::string spec_path = RequireOneSpec(line.positionals(), command);
  campaigns::RareEventRunOptions options;
  options.method = method;
  const auto required = [&](const char* name) {
    const auto value = line.Value(name);
    if (!value || value->empty()) throw UsageError(std::string(command) + " needs --" + name);
    return *value;
  };
  options.variant = required("variant");
  options.requirement = required("requirement");
  options.output_directory = required("out");
  options.budget = static_cast<long>(line.Integer("budget", 10'000, 1, campaigns::CampaignSpec::kMaxFlights));
  options.batch = static_cast<long>(line.Integer("batch", 0, 2, 1'000'000));
  options.threads = static_cast<int>(line.Integer("threads", 0, 1, 1024));
  options.resume = line.Has("resume");
  options.force = line.Has("force");
  options.progress = !line.Has("no-progress");
  if (const auto cov = line.Real("target-cov")) options.target_cov = *cov;
  if (const auto confidence = line.Real("confidence")) options.confidence = *confidence;
  options.shard = ShardFromCommandLine(line);
  if (const auto wait = line.Real("shard-wait")) {
    if (options.shard.count < 2) throw UsageError("--shard-wait needs --shard (or a scheduler's shard index)");
    options.shard_wait_s = *wait;
  }
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(spec_path);
  double reference_probability = 0.0;
  if (reference) {
    nlohmann::json result;
    try {
      result = campaigns::ReadRareEventResult(*reference);
    } catch (const std::runtime_error& error) {
      std::cerr << "ridgeline: " << command << ": --reference: " << error.what() << "\n";
      return kExitInput;
    }
    const nlohmann::json& plan = result["plan"];
    if (result.value("campaign", "") != spec.name || plan.value("kind", "") != "estimate" ||
        plan.value("variant", "") != options.variant || plan.value("requirement", "") != options.requirement) {
      std::cerr << "ridgeline: " << command << ": --reference " << *reference << ": expected an estimate of campaign "
                << spec.name << ", variant " << options.variant << ", requirement \"" << options.requirement << "\"\n";
      return kExitInput;
    }
    reference_probability = campaigns::RareEventEstimateFromJson(result["estimate"]).probability;
  }
  const StopRequest stop;  // restores the default handlers when the command returns
  options.stop = StopRequest::flag();
  campaigns::RareEventRunSummary run;
  try {
    run = campaigns::RunRareEvent(spec, options);
  } catch (const std::invalid_argument& error) {
    std::cerr << "ridgeline: " << command << ": " << error.what() << "\n";
    return kExitInput;
  } catch (const campaigns::SpecError&) {
    throw;
  } catch (const std::runtime_error& error) {
    std::cerr << "ridgeline: " << error.what() << "\n";
    return kExitCannotCreate;
  }
  const std::string& out = options.output_directory;
  const results::RareEventEstimate& estimate = run.estimate;
  const bool search = campaigns::IsSearchMethod(method);
  std::cout << command << " of margin \"" << options.requirement << "\" <= 0, variant " << options.variant
            << ", campaign " << spec.name << ", " << campaigns::RareEventMethodName(method) << ": " << run.flights
            << " flights (" << run.flights_flown << " flown, " << run.flights_resumed << " kept from before";
  if (options.shard.count > 1) {
    std::cout << ", " << run.flights_from_shards << " by the other shards; this is shard " << options.shard.index << "/"
              << options.shard.count;
  }
  std::cout << ")\n";
  if (run.not_evidence > 0) {
    std::cout << "  " << run.not_evidence
              << " flights are no evidence (did not fly or left their world): counted as failures\n";
  }
  if (run.interrupted) {
    if (options.shard.count > 1) {
      std::cout << "interrupted: finished flights are kept; run the same command again to rejoin the shards in " << out
                << "\n";
      return kExitInterrupted;
    }
    std::cout << "interrupted: finished flights are kept; continue with: ridgeline " << command << " " << spec_path
              << " --variant " << options.variant << " --requirement '" << options.requirement << "' --out " << out
              << " --resume (and the same options)\n";
    return kExitInterrupted;
  }
  if (search) {
    if (run.first_failure) {
      std::cout << "  first failure: flight " << *run.first_failure << " (" << *run.first_failure + 1
                << " flights in)\n";
    } else {
      std::cout << "  no failure found in " << run.flights << " flights\n";
    }
    if (reference_probability > 0.0) {
      std::cout << "  plain sampling needs 1/P = " << Short(1.0 / reference_probability)
                << " flights on average to the first failure (P = " << Short(reference_probability) << " from "
                << *reference << ")";
      if (run.first_failure) {
        std::cout << ": the search took "
                  << Short(100.0 * static_cast<double>(*run.first_failure + 1) * reference_probability) << " % of them";
      }
      std::cout << "\n";
    }
  } else {
    std::cout << "  P = " << Short(estimate.probability) << ", CoV " << Short(estimate.cov) << ", "
              << Short(estimate.confidence * 100) << "% interval [" << Short(estimate.lower) << ", "
              << Short(estimate.upper) << "] (" << results::RareEventOutcomeName(estimate.outcome) << ", "
              << estimate.stages << " stages, " << estimate.failures << " failing flights)\n";
    if (estimate.plain_mc_evaluations > 0.0) {
      std::cout << "  plain Monte Carlo for the same CoV: " << Short(estimate.plain_mc_evaluations)
                << " flights (variance reduction " << Short(estimate.variance_reduction) << "x)\n";
    }
  }
  std::cout << "  lowest margins:\n";
  for (const campaigns::RareEventFlight& flight : run.lowest) std::cout << "    " << FlightText(flight) << "\n";
  if (run.most_likely_failure) {
    std::cout << "  most likely failure: " << FlightText(*run.most_likely_failure) << "\n    replay: ridgeline replay "
              << out << " --flight " << run.most_likely_failure->flight << " --variant " << options.variant << "\n";
  }
  std::cout << "result: " << out << "/estimate.json; records: " << out << "/flights/" << options.variant << "/\n";
  return 0;
}

}  // namespace ridgeline::cli
