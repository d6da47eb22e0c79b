#pragma once
/// @file
/// The changing state of a quadrotor (MuJoCo's mjData role). Frames as in
/// vehicle_model.h: world ENU, body FLU.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace ridgeline::vehicle {

/// Integrated state of the rigid body and its motors.
struct VehicleState {
  double time_s = 0.0;                                               ///< Simulation time [s].
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();              ///< Centre of mass, world ENU [m].
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();            ///< Centre-of-mass velocity, world ENU [m/s].
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();      ///< Rotation body FLU -> world ENU (unit).
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  ///< Body rates p, q, r, body FLU [rad/s].
  std::array<double, 4> motor_speed_rad_s{};                         ///< Rotor speeds Omega_1..4 [rad/s], >= 0.
};

/// What acts on the vehicle during one step (held constant over the step).
struct VehicleInputs {
  std::array<double, 4> motor_speed_command_rad_s{};              ///< Commanded rotor speeds [rad/s].
  Eigen::Vector3d external_force_n = Eigen::Vector3d::Zero();     ///< Extra force, world ENU [N] (wind, drag).
  Eigen::Vector3d external_torque_n_m = Eigen::Vector3d::Zero();  ///< Extra torque, body FLU [N m].
  Eigen::Vector3d wind_velocity_m_s = Eigen::Vector3d::Zero();    ///< Air velocity at the vehicle, world ENU [m/s].
  /// Height of each rotor hub above the surface under it, world z [m]
  /// (ground effect); infinity = far from any surface.
  std::array<double, 4> rotor_height_above_surface_m{kFarFromSurface, kFarFromSurface, kFarFromSurface,
                                                     kFarFromSurface};
  static constexpr double kFarFromSurface = 1e9;
};

/// Time derivative of VehicleState (and the accelerations the IMU needs).
struct VehicleStateDerivative {
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();                 ///< d(position)/dt, world [m/s].
  Eigen::Vector3d acceleration_m_s2 = Eigen::Vector3d::Zero();            ///< d(velocity)/dt, world [m/s^2].
  Eigen::Vector4d attitude_rate = Eigen::Vector4d::Zero();                ///< d(q)/dt as (w, x, y, z) [1/s].
  Eigen::Vector3d angular_acceleration_rad_s2 = Eigen::Vector3d::Zero();  ///< d(omega)/dt, body [rad/s^2].
  std::array<double, 4> motor_acceleration_rad_s2{};                      ///< d(Omega_i)/dt [rad/s^2].
};

/// Euler angles (roll phi, pitch theta, yaw psi) of a body -> world rotation,
/// Z-Y-X convention [rad]; pitch in [-pi/2, pi/2].
Eigen::Vector3d EulerAngles(const Eigen::Quaterniond& attitude);
/// Rotation body -> world from Z-Y-X Euler angles (roll, pitch, yaw) [rad].
Eigen::Quaterniond FromEulerAngles(const Eigen::Vector3d& roll_pitch_yaw_rad);

}  // namespace ridgeline::vehicle
