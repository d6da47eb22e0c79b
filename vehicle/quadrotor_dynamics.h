#pragma once
/// @file
/// Nonlinear 6-DOF quadrotor dynamics with first-order motor lag, RK4.
///
/// Governing equations (world ENU, body FLU; R = R(q) body -> world):
///   p' = v
///   m v' = R [0, 0, f_t]^T - m g e_z + f_ext
///   q' = 1/2 q (x) [0, omega]
///   I omega' = tau - omega x (I omega) + tau_ext,  I = diag(Ixx, Iyy, Izz)
///   Omega_i' = (clamp(Omega_cmd_i, Omega_min, Omega_max) - Omega_i) / Tm
/// with [f_t, tau_x, tau_y, tau_z]^T = A [Omega_1^2 .. Omega_4^2]^T (see
/// AllocationMatrix).

#include <Eigen/Core>

#include "vehicle/vehicle_model.h"
#include "vehicle/vehicle_state.h"

namespace ridgeline::vehicle {

/// Maps squared rotor speeds to [collective thrust f_t (N), tau_x, tau_y, tau_z (N m)]:
///   f_t   = cT (O1^2 + O2^2 + O3^2 + O4^2)
///   tau_x = a cT (-O1^2 + O2^2 + O3^2 - O4^2)
///   tau_y = a cT (-O1^2 + O2^2 - O3^2 + O4^2)
///   tau_z = cM (-O1^2 - O2^2 + O3^2 + O4^2),   a = l sqrt(2)/2.
Eigen::Matrix4d AllocationMatrix(const VehicleModel& model);

/// Collective thrust and body torques [f_t, tau_x, tau_y, tau_z] produced by
/// the rotors at `motor_speed_rad_s`.
Eigen::Vector4d RotorWrench(const VehicleModel& model, const std::array<double, 4>& motor_speed_rad_s);

/// Time derivative of `state` under `inputs`.
VehicleStateDerivative ComputeDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                                         const VehicleState& state);

/// Advances `state` by one fixed step dt = model.TimeStep() with classical
/// RK4 (inputs held over the step), then renormalises the attitude
/// quaternion. Rotor speeds stay >= 0.
void Step(const VehicleModel& model, const VehicleInputs& inputs, VehicleState* state);

/// Same as Step with an explicit step `dt_s` [s] (for convergence studies).
void StepWithTimeStep(const VehicleModel& model, const VehicleInputs& inputs, double dt_s,
                      VehicleState* state);

/// Specific force the accelerometer senses, body FLU [m/s^2]:
/// R^T (v' + g e_z). Equals [0, 0, g] at hover.
Eigen::Vector3d SpecificForceBody(const VehicleModel& model, const VehicleState& state,
                                  const VehicleStateDerivative& derivative);

}  // namespace ridgeline::vehicle
