// End-to-end: a campaign whose flights fly off the end of their world is
// warned about before flying, and its flights end as left_world (counted,
// shown, and no evidence for a gate) instead of crashing into ground the
// rangefinder cannot see.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "campaigns/campaign_spec.h"
#include "results/flight_record.h"
#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

const std::string kSpec = test::SourcePath("tests/campaigns/data/leaves_world_campaign.json");

// Flyable region's far x edge: 12 m less the box reach and the beam footprint at 1.9 m.
const double kEdge_m = 12.0 - std::hypot(0.352, 0.352) - 1.9 * std::tan(0.004);

/// Flights of the spec whose drawn speed carries the 14 s track past the edge.
std::vector<int> LeavingFlights() {
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(kSpec);
  std::vector<int> flights;
  for (int flight = 0; flight < spec.flights; ++flight) {
    const double speed = campaigns::DrawParameters(spec, flight)["mission.speed_m_s"].get<double>();
    if (speed * 14.0 > kEdge_m) flights.push_back(flight);
  }
  return flights;
}

/// "0, 2-4, 7": the flight list as the warning writes it.
std::string Ranges(const std::vector<int>& flights) {
  std::ostringstream text;
  for (std::size_t i = 0; i < flights.size();) {
    std::size_t j = i;
    while (j + 1 < flights.size() && flights[j + 1] == flights[j] + 1) ++j;
    text << (i ? ", " : "") << flights[i];
    if (j > i) text << "-" << flights[j];
    i = j + 1;
  }
  return text.str();
}

TEST(LeftWorldCliTest, ValidateWarnsWithTheFlightsWhoseTrackLeavesTheWorld) {
  const std::vector<int> leaving = LeavingFlights();
  ASSERT_GE(leaving.size(), 3u);
  ASSERT_LT(leaving.size(), 12u);
  const auto result = test::Ridgeline("validate " + kSpec);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("warning: " + kSpec + ": the planned track"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find(std::to_string(2 * leaving.size()) + " (flight, variant) pairs"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("variant cascade: flights " + Ranges(leaving) + ";"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("variant pid: flights " + Ranges(leaving) + ";"), std::string::npos) << result.output;
  // A spec whose flights stay inside gets no such warning.
  const auto carton = test::Ridgeline("validate " + test::SourcePath("campaigns/specs/carton_box.json"));
  ASSERT_EQ(carton.exit_code, 0) << carton.output;
  EXPECT_EQ(carton.output.find("warning"), std::string::npos) << carton.output;
}

TEST(LeftWorldCliTest, DryRunListsTheLeavingVariantsOfEveryFlightAndWarns) {
  const std::vector<int> leaving = LeavingFlights();
  const test::TempPath out("left_world_dry");
  const auto result = test::Ridgeline("run " + kSpec + " --out " + out.str() + " --dry-run --no-progress");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find(std::to_string(2 * leaving.size()) + " whose track leaves the world"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("variant cascade: flights " + Ranges(leaving) + ";"), std::string::npos)
      << result.output;
  std::istringstream csv(test::ReadFile(out.path() / "parameters.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "flight,mission.speed_m_s,invalid_variants,left_world_variants");
  for (int flight = 0; std::getline(csv, line); ++flight) {
    const bool leaves = std::find(leaving.begin(), leaving.end(), flight) != leaving.end();
    EXPECT_EQ(line.substr(line.rfind(',') + 1), leaves ? "cascade;pid" : "") << line;
  }
}

TEST(LeftWorldCliTest, FlightsThatLeaveEndAsLeftWorldAreCountedShownAndKeepGatesFromPassing) {
  const std::vector<int> leaving = LeavingFlights();
  const test::TempPath out("left_world_run"), report("left_world_report");
  const auto run = test::Ridgeline("run " + kSpec + " --out " + out.str() + " --no-progress");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(", 0 crashed, 0 diverged, " + std::to_string(2 * leaving.size()) + " left the world, "),
            std::string::npos)
      << run.output;
  const nlohmann::json summary = nlohmann::json::parse(test::ReadFile(out.path() / "summary.json"));
  for (const char* variant : {"cascade", "pid"}) {
    EXPECT_EQ(summary["variants"][variant]["left_world"].get<int>(), static_cast<int>(leaving.size())) << variant;
    EXPECT_EQ(summary["variants"][variant]["crashed"].get<int>(), 0) << variant;
    EXPECT_EQ(summary["variants"][variant]["completed"].get<int>(), 12 - static_cast<int>(leaving.size()));
  }
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(kSpec);
  for (int flight : leaving) {
    const nlohmann::json record =
        nlohmann::json::parse(test::ReadFile(results::RecordPath(out.path(), "cascade", flight)));
    const nlohmann::json& result = record["result"];
    EXPECT_EQ(result["outcome"], "left_world") << flight;
    EXPECT_TRUE(result["crash"].is_null()) << flight;
    const double speed = campaigns::DrawParameters(spec, flight)["mission.speed_m_s"].get<double>();
    EXPECT_NEAR(result["left_world"]["t_s"].get<double>(), kEdge_m / speed, 0.05) << flight;
    EXPECT_GT(result["left_world"]["position_m"][0].get<double>(), kEdge_m) << flight;
  }
  // Gates: the crash rate over the in-world flights would pass; the flights
  // that left keep it from passing (inconclusive, exit 2), none is a crash.
  const auto gate = test::Ridgeline("gate " + out.str() + " --json");
  EXPECT_EQ(gate.exit_code, 2) << gate.output;
  const nlohmann::json verdicts = nlohmann::json::parse(gate.output);
  int gates = 0;
  for (const nlohmann::json& verdict : verdicts) {
    EXPECT_EQ(verdict["verdict"], "INCONCLUSIVE") << verdict.dump();
    EXPECT_EQ(verdict["flights"].get<int>(), 12 - static_cast<int>(leaving.size())) << verdict.dump();
    EXPECT_NE(verdict["detail"].get<std::string>().find(std::to_string(leaving.size()) + " flights left their world"),
              std::string::npos)
        << verdict.dump();
    ++gates;
  }
  EXPECT_EQ(gates, 4);
  // Report: flights.csv names the outcome, summary.json counts it apart.
  const auto written = test::Ridgeline("report " + out.str() + " --out " + report.str());
  ASSERT_EQ(written.exit_code, 0) << written.output;
  const std::string flights_csv = test::ReadFile(report.path() / "flights.csv");
  std::size_t rows = 0;
  for (std::size_t at = flights_csv.find(",left_world,"); at != std::string::npos;
       at = flights_csv.find(",left_world,", at + 1)) {
    ++rows;
  }
  EXPECT_EQ(rows, 2 * leaving.size());
  const nlohmann::json statistics = nlohmann::json::parse(test::ReadFile(report.path() / "summary.json"));
  EXPECT_EQ(statistics["variants"]["cascade"]["left_world"].get<int>(), static_cast<int>(leaving.size()));
  EXPECT_EQ(statistics["variants"]["cascade"]["failure_rates"]["crash"]["trials"].get<int>(),
            12 - static_cast<int>(leaving.size()));
}

TEST(LeftWorldCliTest, FlyPrintsWhereTheFlightLeftItsWorld) {
  const int flight = LeavingFlights().front();
  const auto human = test::Ridgeline("fly " + kSpec + " --variant cascade --flight " + std::to_string(flight));
  ASSERT_EQ(human.exit_code, 0) << human.output;
  EXPECT_EQ(human.output.rfind("outcome: left_world", 0), 0u) << human.output;
  EXPECT_NE(human.output.find("left the world's flyable region at t="), std::string::npos) << human.output;
  const auto json =
      test::Ridgeline("fly " + kSpec + " --variant cascade --flight " + std::to_string(flight) + " --json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const nlohmann::json summary = nlohmann::json::parse(json.output);
  EXPECT_EQ(summary["outcome"], "left_world");
  EXPECT_GT(summary["left_world"]["position_m"][0].get<double>(), kEdge_m);
}

}  // namespace
}  // namespace ridgeline
