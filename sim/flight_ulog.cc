#include "sim/flight_ulog.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "sim/flight.h"

namespace ridgeline::sim {
namespace {

using results::UlogField;
using results::UlogType;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr int kActuatorOutputs = 16;  // actuator_outputs.output[]
constexpr int kActuatorMotors = 12;   // actuator_motors.control[]
constexpr std::uint8_t kRotationDownwardFacing = 25;
constexpr std::uint8_t kDistanceSensorLaser = 0;

std::vector<UlogField> LocalPositionFields() {
  return {{UlogType::kUint64, "timestamp"},  {UlogType::kBool, "xy_valid"},
          {UlogType::kBool, "z_valid"},      {UlogType::kBool, "v_xy_valid"},
          {UlogType::kBool, "v_z_valid"},    {UlogType::kFloat, "x"},
          {UlogType::kFloat, "y"},           {UlogType::kFloat, "z"},
          {UlogType::kFloat, "vx"},          {UlogType::kFloat, "vy"},
          {UlogType::kFloat, "vz"},          {UlogType::kFloat, "heading"},
          {UlogType::kFloat, "dist_bottom"}, {UlogType::kBool, "dist_bottom_valid"}};
}

std::vector<UlogField> AttitudeFields() { return {{UlogType::kUint64, "timestamp"}, {UlogType::kFloat, "q", 4}}; }

std::vector<UlogField> TraceFields() {
  std::vector<UlogField> fields = {{UlogType::kUint64, "timestamp"}};
  for (const char* name : {"time_s", "x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad", "vertical_velocity_m_s",
                           "clearance_true_m", "terrain_height_m", "range_measured_m"}) {
    fields.push_back({UlogType::kDouble, name});
  }
  fields.push_back({UlogType::kBool, "range_valid"});
  for (const char* name : {"height_estimate_m", "vertical_velocity_estimate_m_s", "height_setpoint_m",
                           "vertical_velocity_setpoint_m_s", "thrust_command_n"}) {
    fields.push_back({UlogType::kDouble, name});
  }
  fields.push_back({UlogType::kDouble, "motor_rad_s", 4});
  fields.push_back({UlogType::kBool, "motor_saturated"});
  fields.push_back({UlogType::kDouble, "clearance_3d_m"});
  return fields;
}

float F(double value) { return static_cast<float>(value); }

void PutVector(results::UlogPayload& payload, const Eigen::Vector3d& v) {
  payload.Float(F(v.x())).Float(F(v.y())).Float(F(v.z()));
}

void PutQuaternion(results::UlogPayload& payload, const Eigen::Quaterniond& q) {
  payload.Float(F(q.w())).Float(F(q.x())).Float(F(q.y())).Float(F(q.z()));
}

double HeadingNed(const Eigen::Quaterniond& frd_to_ned) {
  const Eigen::Matrix3d r = frd_to_ned.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

}  // namespace

Eigen::Vector3d EnuToNed(const Eigen::Vector3d& enu) { return {enu.y(), enu.x(), -enu.z()}; }

Eigen::Vector3d FluToFrd(const Eigen::Vector3d& flu) { return {flu.x(), -flu.y(), -flu.z()}; }

Eigen::Quaterniond FluEnuToFrdNed(const Eigen::Quaterniond& flu_to_enu) {
  Eigen::Matrix3d enu_to_ned;
  enu_to_ned << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d frd_to_flu = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Quaterniond q(enu_to_ned * flu_to_enu.toRotationMatrix() * frd_to_flu);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

FlightUlogSink::FlightUlogSink(std::ostream& out, std::vector<std::pair<std::string, std::string>> info)
    : out_(out), info_(std::move(info)) {}

void FlightUlogSink::Begin(const FlightModel& model) {
  results::UlogWriter& writer = writer_.emplace(out_, 0);
  writer.AddInfo("sys_name", "Ridgeline");
  for (const auto& [key, value] : info_) writer.AddInfo(key, value);
  writer.AddInfo("ridgeline_campaign_seed", std::to_string(model.seed.campaign_seed));
  writer.AddInfo("ridgeline_flight", std::to_string(model.seed.flight_index));
  writer.AddFormat("vehicle_local_position", LocalPositionFields());
  writer.AddFormat("vehicle_local_position_groundtruth", LocalPositionFields());
  writer.AddFormat("vehicle_attitude", AttitudeFields());
  writer.AddFormat("vehicle_attitude_groundtruth", AttitudeFields());
  writer.AddFormat(
      "vehicle_attitude_setpoint",
      {{UlogType::kUint64, "timestamp"}, {UlogType::kFloat, "q_d", 4}, {UlogType::kFloat, "thrust_body", 3}});
  writer.AddFormat("vehicle_local_position_setpoint", {{UlogType::kUint64, "timestamp"},
                                                       {UlogType::kFloat, "x"},
                                                       {UlogType::kFloat, "y"},
                                                       {UlogType::kFloat, "z"},
                                                       {UlogType::kFloat, "vx"},
                                                       {UlogType::kFloat, "vy"},
                                                       {UlogType::kFloat, "vz"},
                                                       {UlogType::kFloat, "acceleration", 3},
                                                       {UlogType::kFloat, "thrust", 3},
                                                       {UlogType::kFloat, "yaw"},
                                                       {UlogType::kFloat, "yawspeed"}});
  writer.AddFormat("sensor_combined", {{UlogType::kUint64, "timestamp"},
                                       {UlogType::kFloat, "gyro_rad", 3},
                                       {UlogType::kUint32, "gyro_integral_dt"},
                                       {UlogType::kFloat, "accelerometer_m_s2", 3},
                                       {UlogType::kUint32, "accelerometer_integral_dt"}});
  writer.AddFormat("distance_sensor", {{UlogType::kUint64, "timestamp"},
                                       {UlogType::kUint32, "device_id"},
                                       {UlogType::kFloat, "min_distance"},
                                       {UlogType::kFloat, "max_distance"},
                                       {UlogType::kFloat, "current_distance"},
                                       {UlogType::kInt8, "signal_quality"},
                                       {UlogType::kUint8, "type"},
                                       {UlogType::kUint8, "orientation"}});
  writer.AddFormat("actuator_outputs", {{UlogType::kUint64, "timestamp"},
                                        {UlogType::kUint32, "noutputs"},
                                        {UlogType::kFloat, "output", kActuatorOutputs}});
  writer.AddFormat("actuator_motors",
                   {{UlogType::kUint64, "timestamp"}, {UlogType::kFloat, "control", kActuatorMotors}});
  writer.AddFormat("ridgeline_height_estimate", {{UlogType::kUint64, "timestamp"},
                                                 {UlogType::kFloat, "height_above_ground_m"},
                                                 {UlogType::kBool, "height_valid"},
                                                 {UlogType::kFloat, "vertical_velocity_m_s"},
                                                 {UlogType::kFloat, "vertical_acceleration_m_s2"},
                                                 {UlogType::kFloat, "vertical_velocity_variance"},
                                                 {UlogType::kFloat, "altitude_m"},
                                                 {UlogType::kBool, "altitude_valid"}});
  writer.AddFormat("ridgeline_trace", TraceFields());
  local_position_ = writer.Subscribe("vehicle_local_position");
  local_position_truth_ = writer.Subscribe("vehicle_local_position_groundtruth");
  attitude_ = writer.Subscribe("vehicle_attitude");
  attitude_truth_ = writer.Subscribe("vehicle_attitude_groundtruth");
  attitude_setpoint_ = writer.Subscribe("vehicle_attitude_setpoint");
  local_position_setpoint_ = writer.Subscribe("vehicle_local_position_setpoint");
  sensor_combined_ = writer.Subscribe("sensor_combined");
  distance_sensor_ = writer.Subscribe("distance_sensor");
  actuator_outputs_ = writer.Subscribe("actuator_outputs");
  actuator_motors_ = writer.Subscribe("actuator_motors");
  height_estimate_ = writer.Subscribe("ridgeline_height_estimate");
  trace_ = writer.Subscribe("ridgeline_trace");
}

void FlightUlogSink::OnStep(const FlightModel& model, const FlightData& data) {
  if (!writer_) Begin(model);
  const auto timestamp = static_cast<std::uint64_t>(std::llround(data.state.time_s * 1e6));
  const vehicle::VehicleState& state = data.state;
  const gnc::HeightEstimate& estimate = data.estimator->estimate();
  const gnc::NavigationEstimate* navigation = data.estimator->navigation();
  const Eigen::Quaterniond truth_attitude = FluEnuToFrdNed(state.attitude);
  const Eigen::Quaterniond flown_attitude =
      FluEnuToFrdNed(navigation != nullptr ? navigation->attitude : state.attitude);
  auto emit = [this](std::uint16_t id) {
    writer_->WriteData(id, payload_.bytes());
    payload_.Clear();
  };

  // The estimator's: position and velocity of nav_ekf, the height estimate of every estimator.
  payload_.Uint64(timestamp).Bool(navigation != nullptr).Bool(estimate.altitude_valid).Bool(navigation != nullptr);
  payload_.Bool(true);
  const Eigen::Vector3d position = navigation != nullptr ? EnuToNed(navigation->position_m) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d velocity = navigation != nullptr ? EnuToNed(navigation->velocity_m_s) : Eigen::Vector3d::Zero();
  payload_.Float(navigation != nullptr ? F(position.x()) : kNan).Float(navigation != nullptr ? F(position.y()) : kNan);
  payload_.Float(estimate.altitude_valid ? F(-estimate.altitude_m) : kNan);
  payload_.Float(navigation != nullptr ? F(velocity.x()) : kNan).Float(navigation != nullptr ? F(velocity.y()) : kNan);
  payload_.Float(F(-estimate.vertical_velocity_m_s));
  payload_.Float(navigation != nullptr ? F(HeadingNed(flown_attitude)) : kNan);
  payload_.Float(F(estimate.height_above_ground_m)).Bool(estimate.height_valid);
  emit(local_position_);

  const Eigen::Vector3d true_position = EnuToNed(state.position_m);
  const Eigen::Vector3d true_velocity = EnuToNed(state.velocity_m_s);
  payload_.Uint64(timestamp).Bool(true).Bool(true).Bool(true).Bool(true);
  PutVector(payload_, true_position);
  PutVector(payload_, true_velocity);
  payload_.Float(F(HeadingNed(truth_attitude))).Float(F(data.sample.clearance_m)).Bool(true);
  emit(local_position_truth_);

  payload_.Uint64(timestamp);
  PutQuaternion(payload_, flown_attitude);
  emit(attitude_);
  payload_.Uint64(timestamp);
  PutQuaternion(payload_, truth_attitude);
  emit(attitude_truth_);

  const double max_thrust = model.thrust_limits.max_thrust_n;
  const double thrust_fraction = data.height_command.collective_thrust_n / max_thrust;
  payload_.Uint64(timestamp);
  PutQuaternion(payload_, FluEnuToFrdNed(data.attitude_setpoint));
  payload_.Float(0.0F).Float(0.0F).Float(F(-thrust_fraction));
  emit(attitude_setpoint_);

  const gnc::Track& track = model.track;
  const Eigen::Vector3d track_velocity =
      EnuToNed(Eigen::Vector3d(std::cos(track.heading_rad), std::sin(track.heading_rad), 0.0) * track.speed_m_s);
  payload_.Uint64(timestamp).Float(kNan).Float(kNan).Float(kNan);
  payload_.Float(F(track_velocity.x())).Float(F(track_velocity.y()));
  payload_.Float(F(-data.height_command.vertical_velocity_setpoint_m_s));
  payload_.Float(kNan).Float(kNan).Float(kNan);
  payload_.Float(0.0F).Float(0.0F).Float(F(-thrust_fraction));
  payload_.Float(F(std::numbers::pi / 2.0 - track.heading_rad)).Float(kNan);
  emit(local_position_setpoint_);

  const SensorSuite& sensors = data.sensors;
  if (sensors.imu_delivered) {
    const auto integral_dt_us = static_cast<std::uint32_t>(std::llround(sensors.imu.period_s() * 1e6));
    payload_.Uint64(timestamp);
    PutVector(payload_, FluToFrd(sensors.imu_sample.angular_velocity_rad_s));
    payload_.Uint32(integral_dt_us);
    PutVector(payload_, FluToFrd(sensors.imu_sample.specific_force_m_s2));
    payload_.Uint32(integral_dt_us);
    emit(sensor_combined_);
  }
  if (sensors.range_delivered) {
    const vehicle::RangefinderConfig& range_spec = model.scenario.sensors.rangefinder;
    payload_.Uint64(timestamp).Uint32(0).Float(F(range_spec.min_range_m)).Float(F(range_spec.max_range_m));
    payload_.Float(F(sensors.range.range_m)).Int8(sensors.range.valid ? 100 : 0);
    payload_.Uint8(kDistanceSensorLaser).Uint8(kRotationDownwardFacing);
    emit(distance_sensor_);
  }

  const auto& command = data.inputs.motor_speed_command_rad_s;
  const double max_speed = model.scenario.vehicle.motor_speed_max_rad_s;
  payload_.Uint64(timestamp).Uint32(static_cast<std::uint32_t>(command.size()));
  for (int i = 0; i < kActuatorOutputs; ++i) {
    payload_.Float(i < static_cast<int>(command.size()) ? F(command[static_cast<std::size_t>(i)]) : kNan);
  }
  emit(actuator_outputs_);
  payload_.Uint64(timestamp);
  for (int i = 0; i < kActuatorMotors; ++i) {
    if (i < static_cast<int>(command.size())) {
      const double ratio = command[static_cast<std::size_t>(i)] / max_speed;
      payload_.Float(F(ratio * ratio));
    } else {
      payload_.Float(kNan);
    }
  }
  emit(actuator_motors_);

  payload_.Uint64(timestamp).Float(F(estimate.height_above_ground_m)).Bool(estimate.height_valid);
  payload_.Float(F(estimate.vertical_velocity_m_s)).Float(F(estimate.vertical_acceleration_m_s2));
  payload_.Float(F(estimate.vertical_velocity_variance)).Float(F(estimate.altitude_m)).Bool(estimate.altitude_valid);
  emit(height_estimate_);

  const results::TraceSample& s = data.sample;
  payload_.Uint64(timestamp).Double(s.time_s);
  for (double v : s.position_m) payload_.Double(v);
  for (double v : s.euler_rad) payload_.Double(v);
  payload_.Double(s.vertical_velocity_m_s).Double(s.clearance_m).Double(s.terrain_height_m).Double(s.range_m);
  payload_.Bool(s.range_valid).Double(s.height_estimate_m).Double(s.vertical_velocity_estimate_m_s);
  payload_.Double(s.height_setpoint_m).Double(s.vertical_velocity_setpoint_m_s).Double(s.thrust_command_n);
  for (double v : s.motor_speed_rad_s) payload_.Double(v);
  payload_.Bool(s.motor_saturated).Double(s.clearance_3d_m);
  emit(trace_);
}

}  // namespace ridgeline::sim
