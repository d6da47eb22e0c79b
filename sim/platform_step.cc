#include "sim/platform_step.h"

#include "results/flight_trace.h"
#include "sim/flight_simulation.h"

namespace ridgeline::sim {

gnc::StepResponseMetrics PlatformStepResponse(const ScenarioSpec& scenario_in, const FlightSeed& seed) {
  ScenarioSpec scenario = scenario_in;
  world::BoxObstacle platform;
  platform.center_xy_m = Eigen::Vector2d(-1.0, 0.0);
  platform.size_m = Eigen::Vector3d(3.0, 4.0, kPlatformStepHeightM);
  scenario.world.boxes = {platform};
  scenario.world.x_range_m = Eigen::Vector2d(-3.0, 25.0);
  scenario.world.ceiling_m = 10.0;
  scenario.mission.start_xy_m = Eigen::Vector2d(0.0, 0.0);
  scenario.mission.set_clearance_m = 3.0;
  scenario.mission.duration_s = 41.0;
  results::FlightTrace trace;
  FlyFlight(scenario, seed, &trace);
  gnc::StepResponse response;
  response.stable = true;
  response.final_value = 1.0;
  response.time_step_s = trace.size() > 1 ? trace[1].time_s - trace[0].time_s : 1e-3;
  bool after_edge = false;
  for (const results::TraceSample& sample : trace) {
    if (!after_edge && sample.terrain_height_m < 0.5 * kPlatformStepHeightM) after_edge = true;
    if (after_edge) {
      response.output.push_back((scenario.mission.set_clearance_m + kPlatformStepHeightM - sample.clearance_m) /
                                kPlatformStepHeightM);
    }
  }
  return gnc::ComputeStepMetrics(response);
}

}  // namespace ridgeline::sim
