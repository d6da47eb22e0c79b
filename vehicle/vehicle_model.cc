#include "vehicle/vehicle_model.h"

#include <cmath>
#include <string>

namespace ridgeline::vehicle {

double VehicleModel::HoverMotorSpeed() const { return std::sqrt(mass_kg * gravity_m_s2 / (4.0 * thrust_coefficient)); }

FieldErrors VehicleModel::Validate() const {
  FieldErrors errors;
  RequirePositive("mass_kg", mass_kg, &errors);
  RequireInRange("gravity_m_s2", gravity_m_s2, 0.0, 100.0, &errors);
  RequirePositive("arm_length_m", arm_length_m, &errors);
  RequirePositive("thrust_coefficient", thrust_coefficient, &errors);
  RequirePositive("drag_torque_coefficient", drag_torque_coefficient, &errors);
  RequirePositive("inertia_xx_kg_m2", inertia_xx_kg_m2, &errors);
  RequirePositive("inertia_yy_kg_m2", inertia_yy_kg_m2, &errors);
  RequirePositive("inertia_zz_kg_m2", inertia_zz_kg_m2, &errors);
  RequirePositive("motor_time_constant_s", motor_time_constant_s, &errors);
  RequireNonNegative("motor_speed_min_rad_s", motor_speed_min_rad_s, &errors);
  RequirePositive("motor_speed_max_rad_s", motor_speed_max_rad_s, &errors);
  RequireInRange("integration_rate_hz", integration_rate_hz, 50.0, limits::kMaxIntegrationRateHz, &errors);
  for (int axis = 0; axis < 3; ++axis) {
    RequirePositive("collision_half_extents_m/" + std::to_string(axis), collision_half_extents_m[axis], &errors);
  }
  RequireNonNegative("motor_spin_down_time_constant_s", motor_spin_down_time_constant_s, &errors);
  if (failed_motor < 0 || failed_motor > 4) {
    errors.push_back({"failed_motor", "expected 0 (none) or a motor 1..4, found " + std::to_string(failed_motor)});
  }
  RequireNonNegative("motor_failure_time_s", motor_failure_time_s, &errors);
  RequireInRange("failed_motor_thrust_scale", failed_motor_thrust_scale, 0.0, 1.0, &errors);
  for (int axis = 0; axis < 3; ++axis) {
    RequireNonNegative("drag_linear_n_s_m/" + std::to_string(axis), drag_linear_n_s_m[axis], &errors);
    RequireNonNegative("drag_quadratic_n_s2_m2/" + std::to_string(axis), drag_quadratic_n_s2_m2[axis], &errors);
  }
  RequireNonNegative("rotor_drag_coefficient", rotor_drag_coefficient, &errors);
  RequirePositive("rotor_radius_m", rotor_radius_m, &errors);
  RequireInRange("ground_effect_min_height_ratio", ground_effect_min_height_ratio, 0.3, 100.0, &errors);
  if (errors.empty()) {
    if (motor_speed_max_rad_s <= motor_speed_min_rad_s) {
      errors.push_back({"motor_speed_max_rad_s", "expected more than motor_speed_min_rad_s (" +
                                                     FormatValue(motor_speed_min_rad_s) + "), found " +
                                                     FormatValue(motor_speed_max_rad_s)});
    } else if (motor_speed_max_rad_s <= HoverMotorSpeed()) {
      errors.push_back({"motor_speed_max_rad_s",
                        "expected more than the hover speed sqrt(m g / (4 cT)) = " + FormatValue(HoverMotorSpeed()) +
                            " rad/s, found " + FormatValue(motor_speed_max_rad_s)});
    }
  }
  return errors;
}

}  // namespace ridgeline::vehicle
