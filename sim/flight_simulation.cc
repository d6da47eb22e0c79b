#include "sim/flight_simulation.h"

#include <cmath>
#include <numbers>

#include "sim/flight_deadline.h"
#include "sim/flight_truth.h"
#include "sim/world_extent.h"
#include "gnc/control_allocator.h"
#include "gnc/gnc_config.h"
#include "vehicle/quadrotor_dynamics.h"
#include "vehicle/sample_delay.h"
#include "world/collision_world.h"
#include "world/occupancy_map.h"

namespace ridgeline::sim {
namespace {

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

FlightWorld::FlightWorld(const ScenarioSpec& scenario, const FlightSeed& seed)
    : geometry(world::BuildWorldGeometry(scenario.world,
                                         world::WorldKey(scenario.world, seed.campaign_seed, seed.flight_index))),
      collision(geometry),
      map(geometry) {}

FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed,
                        results::FlightTrace* trace_out) {
  const FlightWorld world(scenario, seed);
  return FlyFlight(scenario, seed, world, trace_out);
}

FlightSummary FlyFlight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world,
                        results::FlightTrace* trace_out) {
  const vehicle::VehicleModel& model = scenario.vehicle;
  const MissionSpec& mission = scenario.mission;
  const world::CollisionWorld& collision = world.collision;
  const world::OccupancyMap& map = world.map;

  vehicle::Imu imu(scenario.sensors.imu,
                   RandomStream(seed.campaign_seed, seed.flight_index, "sensors.imu"));
  vehicle::Rangefinder rangefinder(
      scenario.sensors.rangefinder,
      RandomStream(seed.campaign_seed, seed.flight_index, "sensors.rangefinder"));
  vehicle::Barometer barometer(
      scenario.sensors.barometer,
      RandomStream(seed.campaign_seed, seed.flight_index, "sensors.barometer"));
  vehicle::Magnetometer magnetometer(
      scenario.sensors.magnetometer,
      RandomStream(seed.campaign_seed, seed.flight_index, "sensors.magnetometer"));
  vehicle::Gnss gnss(scenario.sensors.gnss,
                     RandomStream(seed.campaign_seed, seed.flight_index, "sensors.gnss"));
  // Each sensor's samples wait in a delay line for their latency (exact to one step).
  const SensorsSpec& sensors = scenario.sensors;
  using vehicle::SampleDelay;
  SampleDelay<vehicle::ImuSample> imu_delay(SampleDelay<vehicle::ImuSample>::CapacityFor(sensors.imu.rate_hz, sensors.imu.latency_s));
  SampleDelay<vehicle::RangeSample> range_delay(
      SampleDelay<vehicle::RangeSample>::CapacityFor(sensors.rangefinder.rate_hz, sensors.rangefinder.latency_s));
  SampleDelay<vehicle::BarometerSample> barometer_delay(
      SampleDelay<vehicle::BarometerSample>::CapacityFor(sensors.barometer.rate_hz, sensors.barometer.latency_s));
  SampleDelay<vehicle::MagnetometerSample> magnetometer_delay(
      SampleDelay<vehicle::MagnetometerSample>::CapacityFor(sensors.magnetometer.rate_hz, sensors.magnetometer.latency_s));
  SampleDelay<vehicle::GnssSample> gnss_delay(SampleDelay<vehicle::GnssSample>::CapacityFor(sensors.gnss.rate_hz, sensors.gnss.latency_s));
  // Latest delivered samples of the sensors the GNC does not fuse yet.
  vehicle::BarometerSample last_barometer;
  vehicle::MagnetometerSample last_magnetometer;
  vehicle::GnssSample last_gnss;
  vehicle::WindModel wind(scenario.wind, model.TimeStep(),
                          RandomStream(seed.campaign_seed, seed.flight_index, "wind"));

  const std::unique_ptr<gnc::HeightEstimator> estimator_owner =
      gnc::MakeHeightEstimator(scenario.gnc.estimator, model.gravity_m_s2);
  gnc::HeightEstimator& estimator = *estimator_owner;
  gnc::ThrustLimits limits;
  limits.hover_thrust_n = model.mass_kg * model.gravity_m_s2;
  limits.min_thrust_n = 4.0 * model.thrust_coefficient * model.motor_speed_min_rad_s * model.motor_speed_min_rad_s;
  limits.max_thrust_n = 4.0 * model.thrust_coefficient * model.motor_speed_max_rad_s * model.motor_speed_max_rad_s;
  limits.thrust_gain_n = scenario.gnc.height.thrust_gain_n;
  const std::unique_ptr<gnc::HeightController> height_controller =
      gnc::MakeHeightController(scenario.gnc.height, limits, model.gravity_m_s2);
  gnc::HeightSetpointGenerator setpoint_generator(scenario.gnc.height.setpoint, mission.set_clearance_m);
  gnc::AttitudeController attitude_controller(scenario.gnc.attitude);
  const gnc::TrackController track_controller(scenario.gnc.track, model.gravity_m_s2);
  const gnc::ControlAllocator allocator(model, scenario.gnc.mixer.Priority());

  gnc::Track track;
  track.heading_rad = mission.heading_deg * std::numbers::pi / 180.0;
  track.speed_m_s = mission.speed_m_s;
  const double start_surface = collision.SurfaceHeightAt(mission.start_xy_m.x(), mission.start_xy_m.y());
  track.start_m = Eigen::Vector3d(mission.start_xy_m.x(), mission.start_xy_m.y(),
                                  start_surface + mission.set_clearance_m);

  // Start in trimmed level flight at the set clearance, already at speed.
  vehicle::VehicleState state;
  state.position_m = track.start_m;
  state.velocity_m_s = Eigen::Vector3d(std::cos(track.heading_rad), std::sin(track.heading_rad), 0.0) * track.speed_m_s;
  state.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(track.heading_rad, Eigen::Vector3d::UnitZ()));
  state.motor_speed_rad_s.fill(model.HoverMotorSpeed());
  vehicle::VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  // An estimator with navigation states (nav_ekf) gets the launch state from
  // the mission (track start, speed, heading) and from then on only sensors;
  // the attitude and track loops fly on its estimate. The others keep the
  // true attitude and position there (the paper's ideal flight controller).
  estimator.InitialiseNavigation(state.position_m, state.velocity_m_s, state.attitude);
  const gnc::NavigationEstimate* const navigation = estimator.navigation();

  const Eigen::Vector3d collision_half_extents(model.collision_half_extents_m[0],
                                               model.collision_half_extents_m[1],
                                               model.collision_half_extents_m[2]);
  FlightTruth truth(collision, collision_half_extents);
  const double dt = model.TimeStep();
  const auto steps = static_cast<long>(std::llround(mission.duration_s / dt));
  DivergenceMonitor divergence(scenario.divergence, model);
  // Past this region the truth would see ground the rangefinder's map does not hold.
  const FlyableRegion flyable = MakeFlyableRegion(scenario);

  FlightSummary summary;
  results::FlightTrace trace;
  trace.reserve(static_cast<std::size_t>(steps) + 1);
  vehicle::RangeSample last_range;
  gnc::HeightCommand height_command =
      gnc::MakeHeightCommand(limits, 0.0, false, std::nan(""));
  bool allocation_saturated = false;
  double height_setpoint = mission.set_clearance_m;
  double last_imu_time = 0.0;
  bool have_imu = false;

  for (long k = 0; k <= steps; ++k) {
    if ((k & 1023) == 0) CheckFlightDeadline();  // wall-time limit of campaign runs (flight_deadline.h)
    state.time_s = static_cast<double>(k) * dt;
    const double time = state.time_s;
    const Eigen::Matrix3d rotation = state.attitude.toRotationMatrix();
    // Attitude for the estimator's prediction, its tilt correction and the
    // height loop: its own estimate when it has one.
    const Eigen::Matrix3d flown_rotation = navigation != nullptr ? navigation->attitude.toRotationMatrix() : rotation;
    const double cos_tilt = flown_rotation(2, 2);

    if (rangefinder.Due(time)) range_delay.Push(rangefinder.Sample(state, map), time + sensors.rangefinder.latency_s);
    const bool range_due = range_delay.Pop(time, &last_range);
    if (barometer.Due(time)) {
      const double height_above_ground =
          state.position_m.z() - collision.SurfaceHeightAt(state.position_m.x(), state.position_m.y());
      barometer_delay.Push(barometer.Sample(state, height_above_ground), time + sensors.barometer.latency_s);
    }
    bool barometer_due = false;
    while (barometer_delay.Pop(time, &last_barometer)) barometer_due = true;
    const vehicle::BarometerSample& barometer_sample = last_barometer;
    if (magnetometer.Due(time)) magnetometer_delay.Push(magnetometer.Sample(state), time + sensors.magnetometer.latency_s);
    bool magnetometer_due = false;
    while (magnetometer_delay.Pop(time, &last_magnetometer)) magnetometer_due = true;
    if (gnss.Due(time)) {
      const vehicle::GnssSample fix = gnss.Measure(state);
      gnss_delay.Push(fix, fix.time_s);
    }
    bool gnss_due = false;
    while (gnss_delay.Pop(time, &last_gnss)) gnss_due = true;
    // Aid sources delivered this step, fused after the IMU prediction when one arrives.
    auto fuse_aids = [&] {
      if (barometer_due) estimator.FuseBarometer(barometer_sample);
      if (gnss_due && last_gnss.valid) estimator.FuseGnss(last_gnss);
      if (magnetometer_due) estimator.FuseMagnetometer(last_magnetometer);
      if (range_due) estimator.FuseRange(last_range, cos_tilt);
    };

    if (imu.Due(time)) {
      imu_delay.Push(imu.Sample(model, state, vehicle::ComputeAcceleration(model, inputs, state)),
                     time + sensors.imu.latency_s);
    }
    vehicle::ImuSample imu_sample;
    if (imu_delay.Pop(time, &imu_sample)) {
      const double imu_dt = have_imu ? time - last_imu_time : imu.period_s();
      estimator.Predict(imu_sample, flown_rotation, imu_dt);
      fuse_aids();

      const Eigen::Quaterniond attitude_setpoint =
          navigation != nullptr ? track_controller.Update(track, navigation->position_m, navigation->velocity_m_s)
                                : track_controller.Update(track, state.position_m, state.velocity_m_s);
      const Eigen::Vector3d torque =
          navigation != nullptr
              ? attitude_controller.Update(attitude_setpoint, navigation->attitude, navigation->angular_velocity_rad_s, imu_dt)
              : attitude_controller.Update(attitude_setpoint, state.attitude, imu_sample.angular_velocity_rad_s, imu_dt);
      gnc::HeightEstimate controller_estimate = estimator.estimate();
      controller_estimate.cos_tilt = cos_tilt;
      // Altitude for the setpoint modes: the estimator's (nav_ekf), else the true altitude.
      const double altitude =
          controller_estimate.altitude_valid ? controller_estimate.altitude_m : state.position_m.z();
      height_setpoint = setpoint_generator.Update(altitude, controller_estimate.height_above_ground_m, imu_dt);
      height_command = height_controller->Update(height_setpoint, controller_estimate, imu_dt);
      const gnc::AllocationResult allocation = allocator.Allocate(height_command.collective_thrust_n, torque);
      inputs.motor_speed_command_rad_s = allocation.motor_speed_command_rad_s;
      allocation_saturated = allocation.saturated;
      last_imu_time = time;
      have_imu = true;
    } else {
      fuse_aids();
    }

    results::TraceSample sample;
    sample.time_s = time;
    sample.position_m = ToArray(state.position_m);
    // Euler angles are only written to the trace CSV (no metric reads them).
    if (trace_out != nullptr) sample.euler_rad = ToArray(vehicle::EulerAngles(state.attitude));
    sample.vertical_velocity_m_s = state.velocity_m_s.z();
    sample.clearance_m = truth.Clearance(state.position_m);
    sample.terrain_height_m = state.position_m.z() - sample.clearance_m;
    sample.range_m = last_range.range_m;
    sample.range_valid = last_range.valid;
    const gnc::HeightEstimate& estimate = estimator.estimate();
    sample.height_estimate_m = estimate.height_above_ground_m;
    sample.vertical_velocity_estimate_m_s = estimate.vertical_velocity_m_s;
    sample.height_setpoint_m = height_setpoint;
    sample.vertical_velocity_setpoint_m_s = height_command.vertical_velocity_setpoint_m_s;
    sample.thrust_command_n = height_command.collective_thrust_n;
    sample.motor_speed_rad_s = state.motor_speed_rad_s;
    sample.motor_saturated = allocation_saturated;
    if (sample.clearance_m < scenario.metrics.clearance_3d_range_m) {
      sample.clearance_3d_m = collision.ClosestDistance(state.position_m, rotation, collision_half_extents,
                                                        scenario.metrics.clearance_3d_range_m);
    }
    trace.push_back(sample);
    summary.flown_s = time;

    if (truth.Touches(state.position_m, rotation)) {
      summary.outcome = FlightOutcome::kCrashed;
      summary.crash = CrashInfo{time, state.position_m};
      break;
    }
    if (k == steps) break;
    if (!flyable.Contains(state.position_m.head<2>())) {
      summary.outcome = FlightOutcome::kLeftWorld;
      summary.world_exit = WorldExitInfo{time, state.position_m};
      break;
    }
    if (model.ground_effect) inputs.rotor_height_above_surface_m = truth.RotorHeights(model, state);
    if (!scenario.wind.Calm()) {
      inputs.wind_velocity_m_s = wind.Update(time, state.position_m.z() - sample.terrain_height_m, state.velocity_m_s);
    }
    vehicle::Step(model, inputs, &state);
    summary.divergence = divergence.Check(state, inputs.motor_speed_command_rad_s);
    if (!summary.divergence.empty()) {
      summary.outcome = FlightOutcome::kDiverged;
      break;
    }
  }

  summary.metrics = results::ComputeFlightMetrics(
      trace, mission.set_clearance_m, scenario.metrics,
      summary.crash ? results::TraceEnd::kContact : results::TraceEnd::kFlown);
  summary.range_samples_fused = estimator.status().range.fused_count;
  summary.range_samples_rejected = estimator.status().range.rejected_count;
  summary.estimator_name = estimator.name();
  summary.barometer_samples_fused = estimator.status().barometer.fused_count;
  summary.barometer_samples_rejected = estimator.status().barometer.rejected_count;
  summary.terrain_resets = estimator.status().terrain_resets;
  if (trace_out != nullptr) *trace_out = std::move(trace);
  return summary;
}

nlohmann::json SummaryToJson(const FlightSummary& summary) {
  nlohmann::json json;
  json["outcome"] = results::OutcomeName(summary.outcome);
  json["crashed"] = summary.outcome == FlightOutcome::kCrashed;
  json["flown_s"] = summary.flown_s;
  if (summary.outcome == FlightOutcome::kDiverged) json["divergence"] = summary.divergence;
  if (summary.world_exit) {
    json["left_world"] = {{"t_s", summary.world_exit->time_s},
                          {"position_m", {summary.world_exit->position_m.x(), summary.world_exit->position_m.y(),
                                          summary.world_exit->position_m.z()}}};
  }
  if (summary.crash) {
    json["crash"] = {{"t_s", summary.crash->time_s},
                     {"position_m", {summary.crash->position_m.x(), summary.crash->position_m.y(),
                                     summary.crash->position_m.z()}}};
  } else {
    json["crash"] = nullptr;
  }
  nlohmann::json events = nlohmann::json::array();
  for (const results::TerrainStepEvent& event : summary.metrics.events) {
    nlohmann::json item;
    item["kind"] = event.kind;
    item["t_s"] = event.time_s;
    item["x_m"] = event.x_m;
    item["step_m"] = event.step_m;
    item["settled"] = event.settled;
    item["adjustment_time_s"] = event.adjustment_time_s ? nlohmann::json(*event.adjustment_time_s) : nlohmann::json(nullptr);
    item["overshoot_m"] = event.overshoot_m;
    item["rise_time_s"] = event.rise_time_s ? nlohmann::json(*event.rise_time_s) : nlohmann::json(nullptr);
    events.push_back(item);
  }
  json["events"] = events;
  json["min_clearance_m"] = summary.metrics.min_clearance_m;
  json["rms_tracking_error_m"] = summary.metrics.rms_tracking_error_m;
  json["max_tracking_error_m"] = summary.metrics.max_tracking_error_m;
  json["motor_saturation_time_s"] = summary.metrics.motor_saturation_time_s;
  json["p95_tracking_error_m"] = summary.metrics.p95_tracking_error_m;
  json["time_below_floor_s"] = summary.metrics.time_below_floor_s;
  json["height_estimate_error_rms_m"] = summary.metrics.height_estimate_error_rms_m;
  json["height_estimate_error_max_m"] = summary.metrics.height_estimate_error_max_m;
  json["min_clearance_3d_m"] = std::isnan(summary.metrics.min_clearance_3d_m)
                                   ? nlohmann::json(nullptr)
                                   : nlohmann::json(summary.metrics.min_clearance_3d_m);
  json["estimator"] = {{"range_fused", summary.range_samples_fused},
                       {"range_rejected", summary.range_samples_rejected},
                       {"name", summary.estimator_name},
                       {"barometer_fused", summary.barometer_samples_fused},
                       {"barometer_rejected", summary.barometer_samples_rejected},
                       {"terrain_resets", summary.terrain_resets}};
  return json;
}

}  // namespace ridgeline::sim
