// Divergent flights: each reason of sim/divergence_monitor.h on hand-built
// states, and end to end a campaign where one variant loses a motor: the
// campaign completes, the failing flights are "diverged" with a reason, and
// the other variant's statistics are those it has when flown alone.

#include "sim/divergence_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/record_store.h"
#include "core/spec_limits.h"
#include "results/campaign_statistics.h"
#include "results/flight_record.h"
#include "results/flight_table_loader.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline::campaigns {
namespace {

using test::TempPath;

vehicle::VehicleState Hover(const vehicle::VehicleModel& model) {
  vehicle::VehicleState state;
  state.position_m = Eigen::Vector3d(0.0, 0.0, 2.0);
  state.motor_speed_rad_s.fill(model.HoverMotorSpeed());
  return state;
}

std::array<double, 4> HoverCommand(const vehicle::VehicleModel& model) {
  std::array<double, 4> command;
  command.fill(model.HoverMotorSpeed());
  return command;
}

Eigen::Quaterniond Roll(double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX()));
}

TEST(DivergenceMonitorTest, GivenHoverThenNothingIsReported) {
  const vehicle::VehicleModel model;
  sim::DivergenceMonitor monitor({}, model);
  for (int step = 0; step < 10000; ++step)
    EXPECT_EQ(monitor.Check(Hover(model), HoverCommand(model)), sim::DivergenceReason::kNone);
}

TEST(DivergenceMonitorTest, GivenTiltBeyondTheLimitThenTiltIsReportedAndJustBelowItIsNot) {
  const vehicle::VehicleModel model;
  sim::DivergenceMonitor monitor({}, model);  // 90 deg
  vehicle::VehicleState state = Hover(model);
  state.attitude = Roll(89.9);
  EXPECT_EQ(monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kNone);
  state.attitude = Roll(90.1);
  EXPECT_EQ(monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kTilt);
  // A non-unit quaternion of the same rotation gives the same answer.
  state.attitude.coeffs() *= 3.0;
  EXPECT_EQ(monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kTilt);
  sim::DivergenceLimits tight;
  tight.max_tilt_deg = 30.0;
  sim::DivergenceMonitor tight_monitor(tight, model);
  state.attitude = Roll(31.0);
  EXPECT_EQ(tight_monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kTilt);
}

TEST(DivergenceMonitorTest, GivenABodyRateBeyondTheLimitThenAngularRateIsReported) {
  const vehicle::VehicleModel model;
  sim::DivergenceMonitor monitor({}, model);  // 35 rad/s
  vehicle::VehicleState state = Hover(model);
  state.angular_velocity_rad_s = Eigen::Vector3d(20.0, 20.0, 20.0);  // |w| = 34.6
  EXPECT_EQ(monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kNone);
  state.angular_velocity_rad_s = Eigen::Vector3d(21.0, 20.0, 20.0);  // |w| = 35.2
  EXPECT_EQ(monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kAngularRate);
}

TEST(DivergenceMonitorTest, GivenANonFiniteStateThenNonFiniteIsReportedFirst) {
  const vehicle::VehicleModel model;
  sim::DivergenceMonitor monitor({}, model);
  vehicle::VehicleState state = Hover(model);
  state.velocity_m_s.z() = std::nan("");
  state.attitude = Roll(120.0);  // also tilted: non_finite wins
  EXPECT_EQ(monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kNonFinite);
}

TEST(DivergenceMonitorTest, GivenRunawayMotorsThenMotorRunawayIsReported) {
  const vehicle::VehicleModel model;
  {
    sim::DivergenceMonitor monitor({}, model);
    std::array<double, 4> command = HoverCommand(model);
    command[2] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(monitor.Check(Hover(model), command), sim::DivergenceReason::kMotorRunaway);
  }
  {
    sim::DivergenceMonitor monitor({}, model);
    vehicle::VehicleState state = Hover(model);
    state.motor_speed_rad_s[1] = model.motor_speed_max_rad_s * 1.01;  // beyond the physical maximum
    EXPECT_EQ(monitor.Check(state, HoverCommand(model)), sim::DivergenceReason::kMotorRunaway);
  }
}

TEST(DivergenceMonitorTest, GivenACommandPinnedAtItsLimitThenMotorRunawayAfterTheConfiguredTimeOnly) {
  const vehicle::VehicleModel model;  // 1 kHz
  sim::DivergenceLimits limits;
  limits.max_motor_pinned_s = 0.5;
  sim::DivergenceMonitor monitor(limits, model);
  std::array<double, 4> command = HoverCommand(model);
  command[0] = model.motor_speed_max_rad_s;
  // 500 steps of 1 ms = 0.5 s pinned: allowed; the 501st step exceeds it.
  for (int step = 0; step < 500; ++step)
    ASSERT_EQ(monitor.Check(Hover(model), command), sim::DivergenceReason::kNone) << step;
  EXPECT_EQ(monitor.Check(Hover(model), command), sim::DivergenceReason::kMotorRunaway);
  // A command that leaves the limit restarts the count.
  sim::DivergenceMonitor again(limits, model);
  for (int step = 0; step < 400; ++step) ASSERT_EQ(again.Check(Hover(model), command), sim::DivergenceReason::kNone);
  ASSERT_EQ(again.Check(Hover(model), HoverCommand(model)), sim::DivergenceReason::kNone);
  for (int step = 0; step < 400; ++step) ASSERT_EQ(again.Check(Hover(model), command), sim::DivergenceReason::kNone);
  // Pinned at the minimum counts too (a monitor watching only the maximum
  // passes the 501st step here); 0 turns the check off.
  command[0] = model.motor_speed_min_rad_s;
  sim::DivergenceMonitor at_minimum(limits, model);
  for (int step = 0; step < 500; ++step)
    ASSERT_EQ(at_minimum.Check(Hover(model), command), sim::DivergenceReason::kNone) << step;
  EXPECT_EQ(at_minimum.Check(Hover(model), command), sim::DivergenceReason::kMotorRunaway);
  limits.max_motor_pinned_s = 0.0;
  sim::DivergenceMonitor off(limits, model);
  for (int step = 0; step < 5000; ++step) ASSERT_EQ(off.Check(Hover(model), command), sim::DivergenceReason::kNone);
}

TEST(DivergenceMonitorTest, LimitsAreValidated) {
  sim::DivergenceLimits limits;
  limits.max_tilt_deg = 0.0;
  limits.max_angular_rate_rad_s = -1.0;
  limits.max_motor_pinned_s = std::nan("");
  const FieldErrors errors = limits.Validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].path, "max_tilt_deg");
  EXPECT_EQ(errors[1].path, "max_angular_rate_rad_s");
  EXPECT_EQ(errors[2].path, "max_motor_pinned_s");
}

/// The small campaign with a "motor_out" variant whose motor 1 stops at 1 s.
std::string WriteMotorFailureSpec(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  nlohmann::json spec = nlohmann::json::parse(test::ReadFile(test::SmallCampaign()));
  spec["dispersions"].erase("mission.heading_deg");  // its CSV is beside the original
  spec["variants"] = {{"pid", {{"gnc.height.controller", "pid"}}},
                      {"motor_out",
                       {{"gnc.height.controller", "pid"},
                        {"vehicle.failed_motor", 1},
                        {"vehicle.motor_failure_time_s", 1.0},
                        {"vehicle.failed_motor_thrust_scale", 0.0}}}};
  std::string path = (directory / "spec.json").string();
  std::ofstream(path) << spec.dump(2);
  return path;
}

TEST(DivergenceCampaignTest,
     GivenAVariantThatLosesAMotorWhenTheCampaignRunsThenItCompletesAndTheOtherStatisticsAreUnaffected) {
  const TempPath specs("divergence_spec"), both("divergence_both"), alone("divergence_alone");
  const CampaignSpec spec = LoadCampaignSpec(WriteMotorFailureSpec(specs.path()));
  // Given a campaign of a healthy variant and one that loses motor 1 at t = 1 s,
  RunOptions options;
  options.output_directory = both.str();
  options.flights = 4;
  options.threads = 2;
  // when it runs,
  const CampaignRunSummary run = RunCampaign(spec, options);
  // then it completes: every flight has a record, the failing ones classified.
  EXPECT_FALSE(run.interrupted);
  EXPECT_EQ(run.flights_flown, 8);
  EXPECT_EQ(run.infrastructure_errors, 0);
  const nlohmann::json& failing = run.summary["variants"]["motor_out"];
  EXPECT_EQ(failing["flights"], 4);
  EXPECT_EQ(failing["completed"].get<int>(), 0) << failing.dump();
  EXPECT_EQ(failing["min_clearance_m"]["count"], failing["crashed"]);  // diverged flights are left out
  int classified = 0;
  for (const auto& [reason, count] : failing["divergence_reasons"].items()) {
    EXPECT_TRUE(reason == "tilt" || reason == "angular_rate" || reason == "motor_runaway") << reason;
    classified += count.get<int>();
  }
  EXPECT_EQ(classified, failing["diverged"].get<int>());
  EXPECT_GT(classified, 0) << failing.dump();
  for (int flight = 0; flight < 4; ++flight) {
    const nlohmann::json record =
        nlohmann::json::parse(test::ReadFile(results::RecordPath(both.path(), "motor_out", flight)));
    if (record["result"]["outcome"] == "diverged") {
      // Caught soon after the failure, not at the end of the 4 s flight.
      EXPECT_LT(record["result"]["flown_s"].get<double>(), 3.0);
      EXPECT_TRUE(record["result"]["divergence"].is_string());
    }
  }
  // And the healthy variant's summary and statistics equal a run of it alone.
  options.output_directory = alone.str();
  options.variants = {"pid"};
  const CampaignRunSummary pid_alone = RunCampaign(spec, options);
  EXPECT_EQ(run.summary["variants"]["pid"], pid_alone.summary["variants"]["pid"]);
  const results::FlightTable table = results::LoadFlightTable(both.str());
  const results::FlightTable alone_table = results::LoadFlightTable(alone.str());
  const results::CampaignStatistics statistics = results::ComputeCampaignStatistics(table);
  const results::CampaignStatistics alone_statistics = results::ComputeCampaignStatistics(alone_table);
  EXPECT_EQ(results::ToJson(statistics)["variants"]["pid"], results::ToJson(alone_statistics)["variants"]["pid"]);
  // The failing variant counts its diverged flights in the rate and keeps
  // their numbers out of the clearance distribution.
  const nlohmann::json failing_statistics = results::ToJson(statistics)["variants"]["motor_out"];
  EXPECT_EQ(failing_statistics["failure_rates"]["diverged"]["failures"], failing["diverged"])
      << failing_statistics.dump();
  EXPECT_EQ(failing_statistics["metrics"]["min_clearance_m"]["count"], failing["crashed"]) << failing_statistics.dump();
}

TEST(DivergenceCampaignTest, GivenAStuckFlightThenTheWallTimeLimitStopsItAndTheCampaignCompletes) {
  const TempPath specs("stuck_spec"), out("stuck_out");
  std::filesystem::create_directories(specs.path());
  nlohmann::json document = nlohmann::json::parse(test::ReadFile(test::SmallCampaign()));
  document["dispersions"].erase("mission.heading_deg");
  // Given "stuck", standing in for a flight that hangs: an hour of flight with a
  // 17-ray rangefinder at 1 kHz, 3.6e6 dear steps, about 10 s of work at the
  // least on a fast machine, while the ordinary 4 s flights take milliseconds
  // (well under a second even under a sanitizer on a loaded machine). The
  // margins on both sides of the 2 s limit keep the test independent of load.
  document["variants"] = {{"pid", {{"gnc.height.controller", "pid"}}},
                          {"stuck",
                           {{"gnc.height.controller", "pid"},
                            {"mission.duration_s", limits::kMaxDurationS},
                            {"mission.speed_m_s", 0.0},
                            {"sensors.rangefinder.rate_hz", 1000.0},
                            {"sensors.rangefinder.beam_ring_rays", limits::kMaxRingRays}}}};
  document["dispersions"].erase("mission.speed_m_s");
  document["dispersions"].erase("sensors.rangefinder.rate_hz");
  const std::string path = (specs.path() / "spec.json").string();
  std::ofstream(path) << document.dump(2);
  const CampaignSpec spec = LoadCampaignSpec(path);
  RunOptions options;
  options.output_directory = out.str();
  options.flights = 2;
  options.threads = 2;
  options.max_attempts = 1;
  options.flight_wall_time_limit_s = 2.0;
  // when the campaign runs with a 2 s wall-time limit per flight,
  const CampaignRunSummary run = RunCampaign(spec, options);
  // then the stuck flights are stopped and recorded as infrastructure errors,
  // the others complete, and so does the campaign.
  EXPECT_FALSE(run.interrupted);
  EXPECT_EQ(run.summary["variants"]["stuck"]["infrastructure_errors"], 2);
  EXPECT_EQ(run.summary["variants"]["pid"]["infrastructure_errors"], 0);
  const nlohmann::json record = nlohmann::json::parse(test::ReadFile(results::RecordPath(out.path(), "stuck", 0)));
  EXPECT_EQ(record["result"]["outcome"], "infrastructure_error");
  EXPECT_NE(record["result"]["error"].get<std::string>().find("wall"), std::string::npos) << record.dump();
}

}  // namespace
}  // namespace ridgeline::campaigns
