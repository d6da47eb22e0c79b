#pragma once
/// @file
/// Full-rate time history of one flight: what `fly --trace` writes and what
/// the per-flight metrics are computed from.

#include <array>
#include <limits>
#include <ostream>
#include <vector>

namespace ridgeline::results {

/// One physics step. World ENU, metres, seconds, radians.
struct TraceSample {
  double time_s = 0.0;                 ///< Simulation time [s].
  std::array<double, 3> position_m{};  ///< Centre of mass, world ENU [m].
  std::array<double, 3> euler_rad{};   ///< Roll, pitch, yaw (Z-Y-X) [rad].
  double vertical_velocity_m_s = 0.0;  ///< True d(z)/dt [m/s].
  double clearance_m = 0.0;            ///< True clearance: exact ray straight down from the centre of mass [m].
  double terrain_height_m = 0.0;       ///< True surface height under the centre of mass, z - clearance [m].
  double range_m = 0.0;                ///< Latest measured rangefinder range (0 when invalid) [m].
  bool range_valid = false;            ///< Validity of range_m.
  double height_estimate_m = 0.0;      ///< Estimated height above ground [m].
  double vertical_velocity_estimate_m_s = 0.0;  ///< Estimated vertical velocity [m/s].
  double height_setpoint_m = 0.0;               ///< Set clearance [m].
  double vertical_velocity_setpoint_m_s = 0.0;  ///< Inner-loop setpoint (NaN for single-loop) [m/s].
  double thrust_command_n = 0.0;                ///< Commanded collective thrust [N].
  std::array<double, 4> motor_speed_rad_s{};    ///< Rotor speeds [rad/s].
  bool motor_saturated = false;                 ///< Allocation hit a rotor limit.
  /// 3D clearance: closest distance from the vehicle's collision box to any
  /// surface (0 when touching) [m]; NaN when the flight loop did not compute it.
  double clearance_3d_m = std::numeric_limits<double>::quiet_NaN();
};

using FlightTrace = std::vector<TraceSample>;

/// Writes a trace as CSV row by row as the flight steps: the header row
/// (units in column names) at construction, then one row per Row call.
/// `out` must outlive the writer.
class TraceCsvWriter {
 public:
  explicit TraceCsvWriter(std::ostream& out);
  void Row(const TraceSample& sample);

 private:
  std::ostream& out_;
};

/// Writes `trace` as CSV with a header row (units in column names): the
/// bytes a TraceCsvWriter writes for the same samples.
void WriteTraceCsv(const FlightTrace& trace, std::ostream& out);

}  // namespace ridgeline::results
