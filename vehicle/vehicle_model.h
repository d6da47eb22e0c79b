#pragma once
/// @file
/// The fixed parameters of a quadrotor (MuJoCo's mjModel role).
///
/// Frames (right-handed, used everywhere in Ridgeline):
///  - world: ENU, x east, y north, z up [m];
///  - body: FLU, x forward, y left, z up, origin at the centre of mass.
/// Attitude is the rotation body -> world, Euler angles are Z-Y-X (yaw psi
/// about world z, then pitch theta about the new y, then roll phi about the
/// new x). With these frames a positive pitch tilts the nose down and
/// accelerates the vehicle along +x: x'' = +g theta, y'' = -g phi at hover
/// (the paper's u' = -g theta, v' = g phi carry its own frame signs).
///
/// Rotor layout, quad-X with PX4's numbering, arm length l at 45 degrees:
///   motor 1 front-right (+a, -a), spins counter-clockwise seen from above
///   motor 2 rear-left   (-a, +a), counter-clockwise
///   motor 3 front-left  (+a, +a), clockwise
///   motor 4 rear-right  (-a, -a), clockwise
/// with a = l sqrt(2)/2. A counter-clockwise rotor's drag torque on the body
/// is -cM Omega^2 about body z.

#include <array>

#include "core/field_error.h"

namespace ridgeline::vehicle {

/// Quadrotor parameters; defaults are the paper's Table 1.
struct VehicleModel {
  double mass_kg = 1.12;                      ///< Total mass m [kg].
  double gravity_m_s2 = 9.81;                 ///< Gravitational acceleration g [m/s^2].
  double arm_length_m = 0.225;                ///< Centre to rotor axis l [m].
  double thrust_coefficient = 1.394e-7;       ///< cT: rotor thrust = cT Omega^2 [N s^2/rad^2].
  double drag_torque_coefficient = 2.857e-9;  ///< cM: rotor drag torque = cM Omega^2 [N m s^2/rad^2].
  double inertia_xx_kg_m2 = 0.0093;           ///< Ixx about body x [kg m^2].
  double inertia_yy_kg_m2 = 0.0088;           ///< Iyy about body y [kg m^2].
  double inertia_zz_kg_m2 = 0.0189;           ///< Izz about body z [kg m^2].
  double motor_time_constant_s = 0.153;       ///< Tm of the first-order motor lag (paper Table 4) [s].
  /// Lowest commandable rotor speed [rad/s] (idle; chosen, the paper gives none).
  double motor_speed_min_rad_s = 1000.0;
  /// Highest rotor speed [rad/s]: 6500 rad/s gives a thrust-to-weight ratio of
  /// 2.14 with Table 1 (chosen, the paper gives none).
  double motor_speed_max_rad_s = 6500.0;
  /// Half extents of the collision box used for crash detection, body frame [m]:
  /// arm plus propeller radius (0.225 + 0.127 m for 10-inch props) and a 6 cm
  /// tall body.
  std::array<double, 3> collision_half_extents_m{0.352, 0.352, 0.06};
  double integration_rate_hz = 1000.0;  ///< Fixed RK4 step rate [Hz].
  /// Motor lag when slowing down [s]; 0 = motor_time_constant_s for both
  /// directions (small-quad simulators use 0.0125 s up, 0.025 s down).
  double motor_spin_down_time_constant_s = 0.0;
  int failed_motor = 0;               ///< Motor (1..4) that fails; 0 = none.
  double motor_failure_time_s = 0.0;  ///< Flight time from which the failed motor is weak [s].
  /// Thrust (and drag torque) of the failed motor as a fraction of nominal [-].
  double failed_motor_thrust_scale = 0.0;
  /// Body drag, linear term per body axis FLU: f = -D1 v_air [N s/m]; 0 = off (the paper gives none).
  std::array<double, 3> drag_linear_n_s_m{0.0, 0.0, 0.0};
  /// Body drag, quadratic term per body axis: f = -D2 |v| v [N s^2/m^2]; 0 = off
  /// (the paper gives none; 0.5 rho Cd A with Cd 1 and A 0.05 m^2 side-on,
  /// 0.1 m^2 from above gives {0.03, 0.03, 0.06}). Wind acts only through drag.
  std::array<double, 3> drag_quadratic_n_s2_m2{0.0, 0.0, 0.0};
  /// Rotor (induced) drag: f = -k (sum Omega_i) v_air,xy (body x, y) [N s/m per rad/s]; 0 = off.
  double rotor_drag_coefficient = 0.0;
  /// Cheeseman-Bennett ground effect on each rotor: T / T_inf = 1 / (1 - (R / (4 z))^2).
  bool ground_effect = true;
  double rotor_radius_m = 0.127;  ///< Propeller radius R (10-inch props) [m].
  /// Lowest z / R used in the ground-effect factor (the form is singular at 1/4) [-].
  double ground_effect_min_height_ratio = 0.5;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("mass_kg", mass_kg);
    visitor.Optional("gravity_m_s2", gravity_m_s2);
    visitor.Optional("arm_length_m", arm_length_m);
    visitor.Optional("thrust_coefficient", thrust_coefficient);
    visitor.Optional("drag_torque_coefficient", drag_torque_coefficient);
    visitor.Optional("inertia_xx_kg_m2", inertia_xx_kg_m2);
    visitor.Optional("inertia_yy_kg_m2", inertia_yy_kg_m2);
    visitor.Optional("inertia_zz_kg_m2", inertia_zz_kg_m2);
    visitor.Optional("motor_time_constant_s", motor_time_constant_s);
    visitor.Optional("motor_speed_min_rad_s", motor_speed_min_rad_s);
    visitor.Optional("motor_speed_max_rad_s", motor_speed_max_rad_s);
    visitor.Optional("collision_half_extents_m", collision_half_extents_m);
    visitor.Optional("integration_rate_hz", integration_rate_hz);
    visitor.Optional("motor_spin_down_time_constant_s", motor_spin_down_time_constant_s);
    visitor.Optional("failed_motor", failed_motor);
    visitor.Optional("motor_failure_time_s", motor_failure_time_s);
    visitor.Optional("failed_motor_thrust_scale", failed_motor_thrust_scale);
    visitor.Optional("drag_linear_n_s_m", drag_linear_n_s_m);
    visitor.Optional("drag_quadratic_n_s2_m2", drag_quadratic_n_s2_m2);
    visitor.Optional("rotor_drag_coefficient", rotor_drag_coefficient);
    visitor.Optional("ground_effect", ground_effect);
    visitor.Optional("rotor_radius_m", rotor_radius_m);
    visitor.Optional("ground_effect_min_height_ratio", ground_effect_min_height_ratio);
  }
  /// Range checks; also refuses a model whose maximum thrust cannot hover it.
  FieldErrors Validate() const;

  /// Rotor speed at which four rotors carry the weight: sqrt(m g / (4 cT)) [rad/s].
  double HoverMotorSpeed() const;
  /// Physics step 1 / integration_rate_hz [s].
  double TimeStep() const { return 1.0 / integration_rate_hz; }
};

}  // namespace ridgeline::vehicle
