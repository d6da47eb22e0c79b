#include "results/flight_trace.h"

#include <iomanip>

namespace ridgeline::results {

TraceCsvWriter::TraceCsvWriter(std::ostream& out) : out_(out) {
  out << "time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vertical_velocity_m_s,clearance_true_m,"
         "terrain_height_m,range_measured_m,range_valid,height_estimate_m,"
         "vertical_velocity_estimate_m_s,height_setpoint_m,vertical_velocity_setpoint_m_s,"
         "thrust_command_n,motor_1_rad_s,motor_2_rad_s,motor_3_rad_s,motor_4_rad_s,motor_saturated,clearance_3d_m\n";
  out << std::setprecision(10);
}

void TraceCsvWriter::Row(const TraceSample& s) {
  std::ostream& out = out_;
  out << s.time_s;
  for (double v : s.position_m) out << ',' << v;
  for (double v : s.euler_rad) out << ',' << v;
  out << ',' << s.vertical_velocity_m_s << ',' << s.clearance_m << ',' << s.terrain_height_m << ',' << s.range_m << ','
      << (s.range_valid ? 1 : 0) << ',' << s.height_estimate_m << ',' << s.vertical_velocity_estimate_m_s << ','
      << s.height_setpoint_m << ',' << s.vertical_velocity_setpoint_m_s << ',' << s.thrust_command_n;
  for (double v : s.motor_speed_rad_s) out << ',' << v;
  out << ',' << (s.motor_saturated ? 1 : 0) << ',' << s.clearance_3d_m << '\n';
}

void WriteTraceCsv(const FlightTrace& trace, std::ostream& out) {
  TraceCsvWriter writer(out);
  for (const TraceSample& sample : trace) writer.Row(sample);
}

}  // namespace ridgeline::results
