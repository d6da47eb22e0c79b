#include "sim/flight.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/random_stream.h"
#include "gnc/range_tilt_correction.h"
#include "sim/flight_step_sink.h"

namespace ridgeline::sim {
namespace {

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

gnc::ThrustLimits MakeThrustLimits(const ScenarioSpec& scenario, FlightMode mode) {
  const vehicle::VehicleModel& model = scenario.vehicle;
  gnc::ThrustLimits limits;
  limits.hover_thrust_n = model.mass_kg * model.gravity_m_s2;
  // A rig starts trimmed: level, every rotor's thrust is scaled by the same
  // ground-effect factor at the start height, so the commanded thrust that
  // carries the weight there is m g over that factor.
  if (mode == FlightMode::kRig) {
    limits.hover_thrust_n /= vehicle::GroundEffectFactor(model, scenario.mission.set_clearance_m);
  }
  limits.min_thrust_n = 4.0 * model.thrust_coefficient * model.motor_speed_min_rad_s * model.motor_speed_min_rad_s;
  limits.max_thrust_n = 4.0 * model.thrust_coefficient * model.motor_speed_max_rad_s * model.motor_speed_max_rad_s;
  limits.thrust_gain_n = scenario.gnc.height.thrust_gain_n;
  return limits;
}

gnc::Track MakeTrack(const MissionSpec& mission, const world::CollisionWorld& collision) {
  gnc::Track track;
  track.heading_rad = mission.heading_deg * std::numbers::pi / 180.0;
  track.speed_m_s = mission.speed_m_s;
  const double start_surface = collision.SurfaceHeightAt(mission.start_xy_m.x(), mission.start_xy_m.y());
  track.start_m =
      Eigen::Vector3d(mission.start_xy_m.x(), mission.start_xy_m.y(), start_surface + mission.set_clearance_m);
  return track;
}

RandomStream Stream(const FlightSeed& seed, const char* name) {
  return RandomStream(seed.campaign_seed, seed.flight_index, name);
}

template <class Sample>
vehicle::SampleDelay<Sample> DelayLine(double rate_hz, double latency_s) {
  return vehicle::SampleDelay<Sample>(vehicle::SampleDelay<Sample>::CapacityFor(rate_hz, latency_s));
}

}  // namespace

FlightModel::FlightModel(const ScenarioSpec& scenario_in, const FlightSeed& seed_in, const FlightWorld& world_in,
                         FlightMode mode_in)
    : scenario(scenario_in),
      world(world_in),
      seed(seed_in),
      mode(mode_in),
      dt_s(scenario_in.vehicle.TimeStep()),
      dynamics(scenario_in.vehicle, dt_s),
      steps(static_cast<long>(std::llround(scenario_in.mission.duration_s / dt_s))),
      thrust_limits(MakeThrustLimits(scenario_in, mode_in)),
      track(MakeTrack(scenario_in.mission, world_in.collision)),
      collision_half_extents_m(scenario_in.vehicle.collision_half_extents_m[0],
                               scenario_in.vehicle.collision_half_extents_m[1],
                               scenario_in.vehicle.collision_half_extents_m[2]),
      flyable(MakeFlyableRegion(scenario_in)) {}

SensorSuite::SensorSuite(const ScenarioSpec& scenario, const FlightSeed& seed)
    : imu(scenario.sensors.imu, Stream(seed, "sensors.imu")),
      rangefinder(scenario.sensors.rangefinder, Stream(seed, "sensors.rangefinder")),
      barometer(scenario.sensors.barometer, Stream(seed, "sensors.barometer")),
      magnetometer(scenario.sensors.magnetometer, Stream(seed, "sensors.magnetometer")),
      gnss(scenario.sensors.gnss, Stream(seed, "sensors.gnss")),
      imu_delay(DelayLine<vehicle::ImuSample>(scenario.sensors.imu.rate_hz, scenario.sensors.imu.latency_s)),
      range_delay(DelayLine<vehicle::RangeSample>(scenario.sensors.rangefinder.rate_hz,
                                                  scenario.sensors.rangefinder.latency_s)),
      barometer_delay(DelayLine<vehicle::BarometerSample>(scenario.sensors.barometer.rate_hz,
                                                          scenario.sensors.barometer.latency_s)),
      magnetometer_delay(DelayLine<vehicle::MagnetometerSample>(scenario.sensors.magnetometer.rate_hz,
                                                                scenario.sensors.magnetometer.latency_s)),
      gnss_delay(DelayLine<vehicle::GnssSample>(scenario.sensors.gnss.rate_hz, scenario.sensors.gnss.latency_s)) {}

FlightData::FlightData(const FlightModel& model, const FlightRig* rig)
    : sensors(model.scenario, model.seed),
      wind(model.scenario.wind, model.dt_s, Stream(model.seed, "wind")),
      estimator(gnc::MakeStateEstimator(model.scenario.gnc.estimator, model.scenario.vehicle.gravity_m_s2)),
      height_controller(rig != nullptr && rig->make_height_controller
                            ? rig->make_height_controller(model.thrust_limits)
                            : gnc::MakeHeightController(model.scenario.gnc.height, model.thrust_limits,
                                                        model.scenario.vehicle.gravity_m_s2)),
      setpoint_generator(model.scenario.gnc.height.setpoint, model.scenario.mission.set_clearance_m),
      attitude_controller(model.scenario.gnc.attitude),
      track_controller(model.scenario.gnc.track, model.scenario.vehicle.gravity_m_s2),
      allocator(model.scenario.vehicle, model.scenario.gnc.mixer.Priority()),
      truth(model.world.collision, model.collision_half_extents_m),
      divergence(model.scenario.divergence, model.scenario.vehicle),
      height_setpoint_m(model.scenario.mission.set_clearance_m),
      height_command(gnc::MakeHeightCommand(model.thrust_limits, 0.0, false, std::nan(""))) {
  // Start in trimmed level flight at the set clearance, already at speed.
  const gnc::Track& track = model.track;
  state.position_m = track.start_m;
  state.velocity_m_s = Eigen::Vector3d(std::cos(track.heading_rad), std::sin(track.heading_rad), 0.0) * track.speed_m_s;
  state.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(track.heading_rad, Eigen::Vector3d::UnitZ()));
  state.motor_speed_rad_s.fill(model.scenario.vehicle.HoverMotorSpeed());
  if (model.mode == FlightMode::kRig) {
    state.velocity_m_s.setZero();
    state.motor_speed_rad_s.fill(
        std::sqrt(model.thrust_limits.hover_thrust_n / (4.0 * model.scenario.vehicle.thrust_coefficient)));
  }
  inputs.motor_speed_command_rad_s = state.motor_speed_rad_s;
  // An estimator with navigation states (nav_ekf) gets the launch state from
  // the mission (track start, speed, heading) and from then on only sensors.
  estimator->InitialiseNavigation(state.position_m, state.velocity_m_s, state.attitude);
  series.Reserve(static_cast<std::size_t>(model.steps) + 1);
}

Flight::Flight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world,
               const FlightOptions& options, FlightRecording recording)
    : Flight(scenario, seed, world, nullptr, options, recording) {}

Flight::Flight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world, const FlightRig& rig,
               const FlightOptions& options, FlightRecording recording)
    : Flight(scenario, seed, world, &rig, options, recording) {}

Flight::Flight(const ScenarioSpec& scenario, const FlightSeed& seed, const FlightWorld& world, const FlightRig* rig,
               const FlightOptions& options, FlightRecording recording)
    : model_(scenario, seed, world, rig != nullptr ? FlightMode::kRig : FlightMode::kMission),
      data_(model_, rig),
      deadline_(options),
      recording_(recording),
      step_sink_(options.step_sink),
      loop_feedback_(rig != nullptr                             ? LoopFeedback::kExact
                     : data_.estimator->navigation() != nullptr ? LoopFeedback::kEstimate
                                                                : LoopFeedback::kTruth),
      navigation_(rig != nullptr ? nullptr : data_.estimator->navigation()) {
  if (rig != nullptr) {
    if (!data_.height_controller) throw std::invalid_argument("FlightRig: no height controller");
    rig_setpoint_ = rig->setpoint;
  }
  if (recording_ == FlightRecording::kTrace) data_.trace.reserve(static_cast<std::size_t>(model_.steps) + 1);
}

bool Flight::Step() {
  if (data_.ended) return false;
  const long k = data_.step;
  if (k % FlightDeadline::kCheckEverySteps == 0) deadline_.Check();
  vehicle::VehicleState& state = data_.state;
  state.time_s = static_cast<double>(k) * model_.dt_s;
  data_.rotation = state.attitude.toRotationMatrix();
  // Attitude for the estimator's prediction, its tilt correction and the
  // height loop: the estimator's own when the loops fly on its estimate.
  data_.flown_rotation =
      loop_feedback_ == LoopFeedback::kEstimate ? navigation_->attitude.toRotationMatrix() : data_.rotation;

  SampleSensors();
  if (data_.sensors.imu_delivered) {
    Estimate();
    Guidance();
    Attitude();
    Height();
    Mix();
  } else {
    FuseAids();
  }
  Record();
  CheckContact();
  if (!data_.ended) {
    Advance();
    CheckDivergence();
  }
  ++data_.step;
  return !data_.ended;
}

bool Flight::RunUntil(double time_s) {
  while (!data_.ended && this->time_s() < time_s) Step();
  return !data_.ended;
}

FlightSummary Flight::Finish(results::FlightTrace* trace) {
  while (Step()) {
  }
  FlightSummary& summary = data_.summary;
  summary.metrics =
      results::ComputeFlightMetrics(data_.series, model_.scenario.mission.set_clearance_m, model_.scenario.metrics,
                                    summary.crash ? results::TraceEnd::kContact : results::TraceEnd::kFlown);
  const gnc::EstimatorStatus& status = data_.estimator->status();
  summary.range_samples_fused = status.range.fused_count;
  summary.range_samples_rejected = status.range.rejected_count;
  summary.estimator_name = data_.estimator->name();
  summary.barometer_samples_fused = status.barometer.fused_count;
  summary.barometer_samples_rejected = status.barometer.rejected_count;
  summary.terrain_resets = status.terrain_resets;
  // Above the 3D range the least vertical clearance (an upper bound of the 3D distance) stands for it.
  summary.crash_margin_m = std::min(data_.min_signed_distance_m, summary.metrics.min_clearance_m);
  summary.divergence_margin = data_.divergence.min_margin();
  if (trace != nullptr) *trace = std::move(data_.trace);
  return summary;
}

void Flight::SampleSensors() {
  SensorSuite& s = data_.sensors;
  const SensorsSpec& spec = model_.scenario.sensors;
  const vehicle::VehicleState& state = data_.state;
  const double time = state.time_s;
  if (s.rangefinder.Due(time)) {
    s.range_delay.Push(s.rangefinder.Sample(state, model_.world.map), time + spec.rangefinder.latency_s);
  }
  s.range_delivered = s.range_delay.Pop(time, &s.range);
  if (s.barometer.Due(time)) {
    const double height_above_ground =
        state.position_m.z() - model_.world.collision.SurfaceHeightAt(state.position_m.x(), state.position_m.y());
    s.barometer_delay.Push(s.barometer.Sample(state, height_above_ground), time + spec.barometer.latency_s);
  }
  s.barometer_delivered = false;
  while (s.barometer_delay.Pop(time, &s.barometer_sample)) s.barometer_delivered = true;
  if (s.magnetometer.Due(time)) {
    s.magnetometer_delay.Push(s.magnetometer.Sample(state), time + spec.magnetometer.latency_s);
  }
  s.magnetometer_delivered = false;
  while (s.magnetometer_delay.Pop(time, &s.magnetometer_sample)) s.magnetometer_delivered = true;
  if (s.gnss.Due(time)) {
    const vehicle::GnssSample fix = s.gnss.Measure(state);
    s.gnss_delay.Push(fix, fix.time_s);
  }
  s.gnss_delivered = false;
  while (s.gnss_delay.Pop(time, &s.gnss_fix)) s.gnss_delivered = true;
  if (s.imu.Due(time)) {
    const vehicle::VehicleModel& vehicle = model_.scenario.vehicle;
    s.imu_delay.Push(s.imu.Sample(vehicle, state, model_.dynamics.Acceleration(data_.inputs, state)),
                     time + spec.imu.latency_s);
  }
  s.imu_delivered = s.imu_delay.Pop(time, &s.imu_sample);
}

void Flight::Estimate() {
  const double time = data_.state.time_s;
  data_.imu_dt_s = data_.have_imu ? time - data_.last_imu_time_s : data_.sensors.imu.period_s();
  if (model_.mode == FlightMode::kRig) {
    const vehicle::VehicleState& state = data_.state;
    gnc::HeightEstimate& exact = data_.exact_height;
    exact.height_above_ground_m = data_.truth.Clearance(state.position_m);
    exact.height_valid = true;
    exact.vertical_velocity_m_s = state.velocity_m_s.z();
    // The acceleration of this step's state and held commands, ground effect at this step's rotor heights.
    const vehicle::VehicleModel& vehicle = model_.scenario.vehicle;
    vehicle::VehicleInputs inputs = data_.inputs;
    if (vehicle.ground_effect) inputs.rotor_height_above_surface_m = data_.truth.RotorHeights(vehicle, state);
    exact.vertical_acceleration_m_s2 = model_.dynamics.Acceleration(inputs, state).z();
    exact.cos_tilt = data_.rotation(2, 2);
  } else {
    if (loop_feedback_ == LoopFeedback::kTruth) data_.estimator->SetExternalAttitude(data_.flown_rotation);
    data_.estimator->Predict(data_.sensors.imu_sample, data_.imu_dt_s);
    FuseAids();
  }
  data_.last_imu_time_s = time;
  data_.have_imu = true;
}

void Flight::FuseAids() {
  if (model_.mode == FlightMode::kRig) return;
  const SensorSuite& s = data_.sensors;
  gnc::StateEstimator& estimator = *data_.estimator;
  if (s.barometer_delivered) estimator.FuseBarometer(s.barometer_sample);
  if (s.gnss_delivered && s.gnss_fix.valid) estimator.FuseGnss(s.gnss_fix);
  if (s.magnetometer_delivered) estimator.FuseMagnetometer(s.magnetometer_sample);
  if (s.range_delivered) {
    estimator.FuseRange(s.range, gnc::RangeCosTilt(model_.scenario.gnc.estimator.range_tilt_correction,
                                                   data_.flown_rotation, s.rangefinder.axis_body()));
  }
}

void Flight::Guidance() {
  const vehicle::VehicleState& state = data_.state;
  if (model_.mode == FlightMode::kRig) {
    data_.attitude_setpoint = Eigen::Quaterniond::Identity();
    return;
  }
  data_.attitude_setpoint =
      loop_feedback_ == LoopFeedback::kEstimate
          ? data_.track_controller.Update(model_.track, navigation_->position_m, navigation_->velocity_m_s)
          : data_.track_controller.Update(model_.track, state.position_m, state.velocity_m_s);
}

void Flight::Attitude() {
  switch (loop_feedback_) {
    case LoopFeedback::kEstimate:
      data_.torque_n_m = data_.attitude_controller.Update(data_.attitude_setpoint, navigation_->attitude,
                                                          navigation_->angular_velocity_rad_s, data_.imu_dt_s);
      break;
    case LoopFeedback::kTruth:
      data_.torque_n_m =
          data_.attitude_controller.Update(data_.attitude_setpoint, data_.state.attitude,
                                           data_.sensors.imu_sample.angular_velocity_rad_s, data_.imu_dt_s);
      break;
    case LoopFeedback::kExact:
      data_.torque_n_m = data_.attitude_controller.Update(data_.attitude_setpoint, data_.state.attitude,
                                                          data_.state.angular_velocity_rad_s, data_.imu_dt_s);
      break;
  }
}

void Flight::Height() {
  if (model_.mode == FlightMode::kRig) {
    data_.height_setpoint_m = rig_setpoint_;
    data_.height_command = data_.height_controller->Update(rig_setpoint_, data_.exact_height, data_.imu_dt_s);
    return;
  }
  gnc::HeightEstimate controller_estimate = data_.estimator->estimate();
  controller_estimate.cos_tilt = data_.flown_rotation(2, 2);
  // Altitude for the setpoint modes: the estimator's (nav_ekf), else the true altitude.
  const double altitude =
      controller_estimate.altitude_valid ? controller_estimate.altitude_m : data_.state.position_m.z();
  if (data_.sensors.range_delivered) data_.setpoint_generator.NoteRangeSample(data_.sensors.range.valid);
  data_.height_setpoint_m =
      data_.setpoint_generator.Update(altitude, controller_estimate.height_above_ground_m, data_.imu_dt_s);
  data_.height_command = data_.height_controller->Update(data_.height_setpoint_m, controller_estimate, data_.imu_dt_s);
}

void Flight::Mix() {
  const gnc::AllocationResult allocation =
      data_.allocator.Allocate(data_.height_command.collective_thrust_n, data_.torque_n_m);
  data_.inputs.motor_speed_command_rad_s = allocation.motor_speed_command_rad_s;
  data_.allocation_saturated = allocation.saturated;
}

void Flight::Record() {
  const vehicle::VehicleState& state = data_.state;
  results::TraceSample& sample = data_.sample;
  sample = results::TraceSample{};
  sample.time_s = state.time_s;
  sample.position_m = ToArray(state.position_m);
  if (recording_ == FlightRecording::kTrace || step_sink_ != nullptr) {
    sample.euler_rad = ToArray(vehicle::EulerAngles(state.attitude));
  }
  sample.vertical_velocity_m_s = state.velocity_m_s.z();
  sample.clearance_m = data_.truth.Clearance(state.position_m);
  sample.terrain_height_m = state.position_m.z() - sample.clearance_m;
  sample.range_m = data_.sensors.range.range_m;
  sample.range_valid = data_.sensors.range.valid;
  const gnc::HeightEstimate& estimate = data_.estimator->estimate();
  sample.height_estimate_m = estimate.height_above_ground_m;
  sample.vertical_velocity_estimate_m_s = estimate.vertical_velocity_m_s;
  sample.height_setpoint_m = data_.height_setpoint_m;
  sample.vertical_velocity_setpoint_m_s = data_.height_command.vertical_velocity_setpoint_m_s;
  sample.thrust_command_n = data_.height_command.collective_thrust_n;
  sample.motor_speed_rad_s = state.motor_speed_rad_s;
  sample.motor_saturated = data_.allocation_saturated;
  const double range_3d = model_.scenario.metrics.clearance_3d_range_m;
  if (sample.clearance_m < range_3d) {
    sample.clearance_3d_m = model_.world.collision.ClosestDistance(state.position_m, data_.rotation,
                                                                   model_.collision_half_extents_m, range_3d);
    data_.min_signed_distance_m = std::min(data_.min_signed_distance_m, sample.clearance_3d_m);
  }
  data_.series.Append(sample);
  if (recording_ == FlightRecording::kTrace) data_.trace.push_back(sample);
  data_.summary.flown_s = state.time_s;
  if (step_sink_ != nullptr) step_sink_->OnStep(model_, data_);
}

void Flight::CheckContact() {
  const vehicle::VehicleState& state = data_.state;
  FlightSummary& summary = data_.summary;
  if (data_.truth.Touches(state.position_m, data_.rotation)) {
    summary.outcome = FlightOutcome::kCrashed;
    summary.crash = CrashInfo{state.time_s, state.position_m};
    data_.min_signed_distance_m = std::min(
        data_.min_signed_distance_m,
        model_.world.collision.SignedDistance(state.position_m, data_.rotation, model_.collision_half_extents_m,
                                              model_.scenario.metrics.clearance_3d_range_m));
    data_.ended = true;
  } else if (data_.step == model_.steps) {
    data_.ended = true;
  } else if (!model_.flyable.Contains(state.position_m.head<2>())) {
    // Past this region the truth would see ground the rangefinder's map does not hold.
    summary.outcome = FlightOutcome::kLeftWorld;
    summary.world_exit = WorldExitInfo{state.time_s, state.position_m};
    data_.ended = true;
  }
}

void Flight::Advance() {
  const vehicle::VehicleModel& vehicle = model_.scenario.vehicle;
  vehicle::VehicleState& state = data_.state;
  if (vehicle.ground_effect) data_.inputs.rotor_height_above_surface_m = data_.truth.RotorHeights(vehicle, state);
  if (!model_.scenario.wind.Calm()) {
    data_.inputs.wind_velocity_m_s =
        data_.wind.Update(state.time_s, state.position_m.z() - data_.sample.terrain_height_m, state.velocity_m_s);
  }
  model_.dynamics.Step(data_.inputs, &state);
}

void Flight::CheckDivergence() {
  FlightSummary& summary = data_.summary;
  summary.divergence = data_.divergence.Check(data_.state, data_.inputs.motor_speed_command_rad_s);
  if (summary.divergence != DivergenceReason::kNone) {
    summary.outcome = FlightOutcome::kDiverged;
    data_.ended = true;
  }
}

}  // namespace ridgeline::sim
