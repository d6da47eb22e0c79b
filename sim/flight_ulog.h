#pragma once
/// @file
/// A flight's steps as a PX4 ULog (results/ulog_writer.h): PX4 topic and
/// field names where PX4 has the quantity, Ridgeline-named topics where it
/// has none. Frames as PX4: world NED (x north, y east, z down) from
/// Ridgeline's world ENU, body FRD from body FLU; quaternions [w, x, y, z]
/// rotate body FRD to world NED. The topics, their fields and rates are the
/// table in docs/metrics.md ("PX4 ULog").

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "results/ulog_writer.h"
#include "sim/flight_step_sink.h"

namespace ridgeline::sim {

/// World ENU vector -> world NED: (y, x, -z).
Eigen::Vector3d EnuToNed(const Eigen::Vector3d& enu);
/// Body FLU vector -> body FRD: (x, -y, -z).
Eigen::Vector3d FluToFrd(const Eigen::Vector3d& flu);
/// Rotation body FLU -> world ENU as the rotation body FRD -> world NED (w >= 0).
Eigen::Quaterniond FluEnuToFrdNed(const Eigen::Quaterniond& flu_to_enu);

/// Writes each step to a ULog stream as the flight flies. The first step
/// writes the header, the information messages (sys_name "Ridgeline", the
/// caller's, ridgeline_campaign_seed and ridgeline_flight of the flight's
/// seed), the formats and the subscriptions; each step then adds its data
/// messages, timestamped with the step's simulation time [us].
class FlightUlogSink : public FlightStepSink {
 public:
  /// `out` must outlive the sink; `info` are extra 'I' messages (key, value).
  FlightUlogSink(std::ostream& out, std::vector<std::pair<std::string, std::string>> info);
  void OnStep(const FlightModel& model, const FlightData& data) override;

 private:
  void Begin(const FlightModel& model);

  std::ostream& out_;
  std::vector<std::pair<std::string, std::string>> info_;
  std::optional<results::UlogWriter> writer_;
  results::UlogPayload payload_;
  std::uint16_t local_position_ = 0;
  std::uint16_t local_position_truth_ = 0;
  std::uint16_t attitude_ = 0;
  std::uint16_t attitude_truth_ = 0;
  std::uint16_t attitude_setpoint_ = 0;
  std::uint16_t local_position_setpoint_ = 0;
  std::uint16_t sensor_combined_ = 0;
  std::uint16_t distance_sensor_ = 0;
  std::uint16_t actuator_outputs_ = 0;
  std::uint16_t actuator_motors_ = 0;
  std::uint16_t height_estimate_ = 0;
  std::uint16_t trace_ = 0;
};

}  // namespace ridgeline::sim
