// Spec-level checks of the vehicle, sensor and wind sections.
#include <gtest/gtest.h>

#include "campaigns/campaign_spec.h"
#include "campaigns/spec_json.h"
#include "sim/flight_simulation.h"

namespace ridgeline::campaigns {
namespace {

nlohmann::json SpecWith(const nlohmann::json& scenario_extra) {
  nlohmann::json spec = nlohmann::json::parse(R"({
    "name": "t", "seed": 1, "flights": 1,
    "scenario": {
      "world": {"boxes": [{"center_xy_m": [4.6, 0.0], "size_m": [1.2, 0.8, 0.48]}]},
      "mission": {"start_xy_m": [0, 0], "heading_deg": 0, "speed_m_s": 0.5, "set_clearance_m": 1.9, "duration_s": 3}
    },
    "variants": {"only": {}}
  })");
  spec["scenario"].update(scenario_extra);
  return spec;
}

std::vector<std::string> Problems(const nlohmann::json& document) {
  try {
    ParseCampaignSpec(document, "spec.json");
  } catch (const SpecError& error) {
    return error.messages();
  }
  return {};
}

bool HasProblem(const std::vector<std::string>& problems, const std::string& text) {
  for (const std::string& problem : problems) {
    if (problem.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(VehicleSpecTest, GivenOutOfRangeSensorWindAndVehicleValuesThenEachIsRefusedWithItsJsonPath) {
  const std::vector<std::string> problems = Problems(SpecWith(nlohmann::json::parse(R"({
    "sensors": {
      "imu": {"gyro_noise_density_rad_s_sqrt_hz": -1.0},
      "gnss": {"rate_hz": 2000.0},
      "magnetometer": {"latency_s": -0.5},
      "barometer": {"drift_std_m": -0.1},
      "rangefinder": {"dropout": {"rate_per_s": -2.0}, "out_of_range_report": "never"}
    },
    "vehicle": {"failed_motor": 7},
    "wind": {"gusts": [{"start_s": 1.0, "duration_s": -1.0}]}
  })")));
  EXPECT_TRUE(HasProblem(problems, "spec.json: /scenario/sensors/imu/gyro_noise_density_rad_s_sqrt_hz: expected"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/gnss/rate_hz: expected a number in [0.001, 1000], found 2000"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/magnetometer/latency_s"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/barometer/drift_std_m"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/rangefinder/dropout/rate_per_s"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/sensors/rangefinder/out_of_range_report"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/vehicle/failed_motor"));
  EXPECT_TRUE(HasProblem(problems, "/scenario/wind/gusts/0/duration_s"));
}

TEST(VehicleSpecTest, GivenWindWithoutAnyDragThenSpecIsRefusedBecauseTheWindCouldNotAct) {
  const std::vector<std::string> problems =
      Problems(SpecWith(nlohmann::json::parse(R"({"wind": {"mean_speed_m_s": 3.0}})")));
  EXPECT_TRUE(HasProblem(problems, "/scenario/wind: expected vehicle drag"));
}

TEST(VehicleSpecTest, GivenCrosswindGustAndDragWhenFlyingThenTheVehicleIsBlownDownwind) {
  const CampaignSpec calm = ParseCampaignSpec(SpecWith(nlohmann::json::parse(R"({
    "vehicle": {"drag_quadratic_n_s2_m2": [0.03, 0.03, 0.06], "drag_linear_n_s_m": [0.2, 0.2, 0.2]}
  })")),
                                              "spec.json");
  const CampaignSpec gusty = ParseCampaignSpec(SpecWith(nlohmann::json::parse(R"({
    "vehicle": {"drag_quadratic_n_s2_m2": [0.03, 0.03, 0.06], "drag_linear_n_s_m": [0.2, 0.2, 0.2]},
    "wind": {"gusts": [{"start_s": 0.5, "duration_s": 1.0, "amplitude_m_s": [0.0, 4.0, 0.0]}]}
  })")),
                                               "spec.json");
  results::FlightTrace calm_trace, gusty_trace;
  const sim::FlightSummary calm_summary = sim::FlyFlight(calm.variants[0].scenario, sim::FlightSeed{1, 0}, &calm_trace);
  const sim::FlightSummary gusty_summary =
      sim::FlyFlight(gusty.variants[0].scenario, sim::FlightSeed{1, 0}, &gusty_trace);
  EXPECT_EQ(calm_summary.outcome, results::FlightOutcome::kCompleted);
  EXPECT_EQ(gusty_summary.outcome, results::FlightOutcome::kCompleted);
  double push = 0.0;
  for (std::size_t k = 0; k < gusty_trace.size(); ++k) {
    push = std::max(push, gusty_trace[k].position_m[1] - calm_trace[k].position_m[1]);
  }
  EXPECT_GT(push, 0.01);  // blown toward +y by the 4 m/s gust
}

}  // namespace
}  // namespace ridgeline::campaigns
