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
/// (Tm the spin-down constant when slowing and one is set), and
/// f_ext also holding the body/rotor drag from the airspeed v - wind, rotor
/// thrusts scaled by ground effect and by the failed motor's health.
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

/// Cheeseman-Bennett ground-effect thrust ratio of a rotor at `rotor_height_m`
/// [m] above the surface: 1 / (1 - (R / (4 z))^2) with z / R clamped below at
/// model.ground_effect_min_height_ratio; 1 when model.ground_effect is off.
double GroundEffectFactor(const VehicleModel& model, double rotor_height_m);

/// True when the model has any body or rotor drag term.
bool HasAirframeDrag(const VehicleModel& model);

/// Body-frame drag force [N] from the air-relative velocity v_air = R^T (v - wind):
/// f_i = -D1_i v_i - D2_i |v_i| v_i, plus rotor drag -k (sum Omega) (v_x, v_y, 0).
Eigen::Vector3d AirframeDragBody(const VehicleModel& model, const VehicleInputs& inputs, const VehicleState& state,
                                 const Eigen::Matrix3d& rotation);

/// Rotor wrench with the failed motor's scale and each rotor's ground effect
/// (thrust only; drag torque scales with the failure, not with ground effect).
Eigen::Vector4d RotorWrenchWithEffects(const VehicleModel& model, const VehicleInputs& inputs,
                                       const VehicleState& state);

/// Rotor hub positions in the body frame, motors 1..4 (layout in vehicle_model.h) [m].
std::array<Eigen::Vector3d, 4> RotorPositionsBody(const VehicleModel& model);

/// Time derivative of `state` under `inputs` (wind enters through the drag
/// terms, terrain through inputs.rotor_height_above_surface_m).
VehicleStateDerivative ComputeDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                                         const VehicleState& state);

/// ComputeDerivative(model, inputs, state).acceleration_m_s2 alone, bit for
/// bit, without the rotational and motor terms (the IMU's truth every step):
/// v' = (R e_z T + f_ext + R f_drag) / m - g e_z [m/s^2], world frame.
Eigen::Vector3d ComputeAcceleration(const VehicleModel& model, const VehicleInputs& inputs, const VehicleState& state);

/// Advances `state` by one fixed step dt = model.TimeStep() with classical
/// RK4 (inputs held over the step), then renormalises the attitude
/// quaternion. Rotor speeds stay >= 0.
void Step(const VehicleModel& model, const VehicleInputs& inputs, VehicleState* state);

/// Same as Step with an explicit step `dt_s` [s] (for convergence studies).
void StepWithTimeStep(const VehicleModel& model, const VehicleInputs& inputs, double dt_s, VehicleState* state);

/// Specific force the accelerometer senses, body FLU [m/s^2]:
/// R^T (v' + g e_z). Equals [0, 0, g] at hover.
Eigen::Vector3d SpecificForceBody(const VehicleModel& model, const VehicleState& state,
                                  const Eigen::Vector3d& acceleration_m_s2);

}  // namespace ridgeline::vehicle
