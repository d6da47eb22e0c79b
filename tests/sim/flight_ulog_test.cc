// The flight's PX4 ULog (sim/flight_ulog.h): the frame mapping against
// hand-derived rotations, and every topic read back by an independent reader
// (@foxglove/ulog in node, tests/ulog/check_ulog.mjs) against the CSV trace
// and a JSON dump of the raw Ridgeline values of the same flight.
#include "sim/flight_ulog.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "campaigns/campaign_spec.h"
#include "sim/flight.h"
#include "sim/flight_simulation.h"
#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline::sim {
namespace {

const campaigns::CampaignSpec& CartonBox() {
  static const campaigns::CampaignSpec spec =
      campaigns::LoadCampaignSpec(test::SourcePath("campaigns/specs/carton_box.json"));
  return spec;
}

nlohmann::json Quaternion(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The raw Ridgeline values (world ENU, body FLU) each step, for the reader's check.
class RawDump : public FlightStepSink {
 public:
  void OnStep(const FlightModel& model, const FlightData& data) override {
    if (json["steps"].is_null()) {
      json["motor_speed_max_rad_s"] = model.scenario.vehicle.motor_speed_max_rad_s;
      json["max_thrust_n"] = model.thrust_limits.max_thrust_n;
      json["range_min_m"] = model.scenario.sensors.rangefinder.min_range_m;
      json["range_max_m"] = model.scenario.sensors.rangefinder.max_range_m;
      json["track_heading_rad"] = model.track.heading_rad;
      json["track_speed_m_s"] = model.track.speed_m_s;
      json["imu_period_s"] = data.sensors.imu.period_s();
      json["campaign_seed"] = model.seed.campaign_seed;
      json["flight"] = model.seed.flight_index;
      json["steps"] = nlohmann::json::array();
    }
    const gnc::NavigationEstimate* navigation = data.estimator->navigation();
    const gnc::HeightEstimate& e = data.estimator->estimate();
    nlohmann::json step = {
        {"time_s", data.state.time_s},
        {"attitude", Quaternion(data.state.attitude)},
        {"flown_attitude", Quaternion(navigation != nullptr ? navigation->attitude : data.state.attitude)},
        {"attitude_setpoint", Quaternion(data.attitude_setpoint)},
        {"velocity_m_s", Vector(data.state.velocity_m_s)},
        {"motor_command_rad_s", data.inputs.motor_speed_command_rad_s},
        {"collective_thrust_n", data.height_command.collective_thrust_n},
        {"estimate",
         {e.height_above_ground_m, e.height_valid, e.vertical_velocity_m_s, e.vertical_acceleration_m_s2,
          e.vertical_velocity_variance, e.altitude_m, e.altitude_valid}},
    };
    if (navigation != nullptr) {
      step["navigation"] = {Vector(navigation->position_m), Vector(navigation->velocity_m_s)};
    }
    if (data.sensors.imu_delivered) {
      step["imu"] = {Vector(data.sensors.imu_sample.angular_velocity_rad_s),
                     Vector(data.sensors.imu_sample.specific_force_m_s2)};
    }
    if (data.sensors.range_delivered) step["range"] = {data.sensors.range.range_m, data.sensors.range.valid};
    json["steps"].push_back(step);
  }
  nlohmann::json json;
};

TEST(FlightUlog, FrameMappingMatchesHandDerivedRotations) {
  EXPECT_EQ(EnuToNed({1, 2, 3}), Eigen::Vector3d(2, 1, -3));
  EXPECT_EQ(FluToFrd({1, 2, 3}), Eigen::Vector3d(1, -2, -3));
  // Level, nose east (ENU yaw 0): NED yaw +90 deg about down.
  const Eigen::Quaterniond east = FluEnuToFrdNed(Eigen::Quaterniond::Identity());
  EXPECT_NEAR(east.w(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(east.x(), 0.0, 1e-15);
  EXPECT_NEAR(east.y(), 0.0, 1e-15);
  EXPECT_NEAR(east.z(), std::sqrt(0.5), 1e-15);
  // Level, nose north (ENU yaw +90 deg): NED identity.
  const Eigen::Quaterniond north =
      FluEnuToFrdNed(Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(north.w(), 1.0, 1e-15);
  EXPECT_NEAR(north.vec().norm(), 0.0, 1e-15);
  // Nose north, right wing down by 0.3 rad: FLU roll +0.3 about the nose is FRD roll +0.3.
  const Eigen::Quaterniond rolled =
      FluEnuToFrdNed(Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
  EXPECT_NEAR(rolled.w(), std::cos(0.15), 1e-15);
  EXPECT_NEAR(rolled.x(), std::sin(0.15), 1e-15);
}

TEST(FlightUlog, AStreamedTraceEqualsTheStoredTraceAndLeavesTheSummaryUnchanged) {
  const ScenarioSpec& scenario = CartonBox().FindVariant("cascade")->scenario;
  const FlightSeed seed{7, 2};
  results::FlightTrace stored;
  const FlightSummary stored_summary = FlyFlight(scenario, seed, &stored);
  TraceCollector collector;
  FlightOptions options;
  options.step_sink = &collector;
  const FlightSummary streamed_summary = FlyFlight(scenario, seed, nullptr, options);
  EXPECT_EQ(SummaryToJson(streamed_summary), SummaryToJson(stored_summary));
  std::ostringstream stored_csv;
  std::ostringstream streamed_csv;
  results::WriteTraceCsv(stored, stored_csv);
  results::WriteTraceCsv(collector.trace, streamed_csv);
  EXPECT_EQ(streamed_csv.str(), stored_csv.str());
  EXPECT_EQ(collector.trace.size(), stored.size());
}

TEST(FlightUlog, EveryTopicReadsBackWithAnIndependentReader) {
  for (const char* variant : {"cascade", "cascade_nav_ekf"}) {
    SCOPED_TRACE(variant);
    ScenarioSpec scenario = CartonBox().FindVariant(variant)->scenario;
    scenario.mission.duration_s = 1.5;
    const test::TempPath directory(std::string("flight_ulog_") + variant);
    std::filesystem::create_directories(directory.path());
    const std::string ulog_path = directory.str() + "/flight.ulg";
    const std::string csv_path = directory.str() + "/flight.csv";
    const std::string json_path = directory.str() + "/flight.json";
    {
      std::ofstream ulog(ulog_path, std::ios::binary);
      std::ofstream csv(csv_path);
      FlightUlogSink ulog_sink(ulog, {{"ridgeline_variant", variant}});
      TraceCsvSink csv_sink(csv);
      RawDump dump;
      FlightStepSinks sinks({&ulog_sink, &csv_sink, &dump});
      FlightOptions options;
      options.step_sink = &sinks;
      FlyFlight(scenario, {11, 3}, nullptr, options);
      std::ofstream(json_path) << dump.json.dump();
    }
    const test::CommandResult check = test::Run("node " + test::SourcePath("tests/ulog/check_ulog.mjs") + " " +
                                                ulog_path + " " + csv_path + " " + json_path + " 2>&1");
    EXPECT_EQ(check.exit_code, 0) << check.output;
    EXPECT_NE(check.output.find("ulog check: 12 topics"), std::string::npos) << check.output;
  }
}

}  // namespace
}  // namespace ridgeline::sim
