#pragma once
/// @file
/// Nonlinear 6-DOF quadrotor dynamics with first-order motor lag: the rigid
/// body by RK4, the motor lag exactly.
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

/// What a step needs of a model beyond its fields, computed once per model
/// and time step dt.
struct DynamicsConstants {
  Eigen::Matrix4d allocation;               ///< AllocationMatrix(model) [N s^2, N m s^2].
  double inverse_mass_1_kg;                 ///< 1 / m [1/kg].
  Eigen::Vector3d inverse_inertia_1_kg_m2;  ///< 1 / Ixx, 1 / Iyy, 1 / Izz [1/(kg m^2)].
  bool has_airframe_drag;                   ///< HasAirframeDrag(model).
  double spin_up_decay_half;                ///< exp(-dt / (2 Tm)) [-].
  double spin_up_decay_end;                 ///< exp(-dt / Tm) [-].
  double spin_down_decay_half;              ///< The same with the spin-down constant (Tm when none is set) [-].
  double spin_down_decay_end;               ///< The same with the spin-down constant (Tm when none is set) [-].
};

/// DynamicsConstants of `model` at the time step `dt_s` [s].
/// @throws std::invalid_argument if dt_s is not > 0.
DynamicsConstants ComputeDynamicsConstants(const VehicleModel& model, double dt_s);

/// A vehicle model with its step's constants (the fixed model apart from the
/// changing VehicleState).
///
/// Step advances a state by one fixed step dt (inputs held over the step).
/// The motor lag, linear with the command held, is integrated exactly:
///   Omega_i(t + s) = c_i + (Omega_i(t) - c_i) exp(-s / Tm),
/// c_i the command clamped to [Omega_min, Omega_max], Tm the spin-down
/// constant for a motor that slows when one is set (Omega approaches c_i
/// without crossing it, so this is decided once per step). The rigid body is
/// integrated by classical RK4; its four stages at t, t + dt/2, t + dt/2 and
/// t + dt see the exact rotor speeds (thrust, torques, rotor drag) of their
/// time. The attitude quaternion is then renormalised; rotor speeds stay >= 0.
class QuadrotorDynamics {
 public:
  /// @param model a valid model (VehicleModel::Validate); referred to, so it
  ///        must outlive this object.
  /// @param dt_s the time step [s].
  /// @throws std::invalid_argument if dt_s is not > 0.
  QuadrotorDynamics(const VehicleModel& model, double dt_s);
  /// At dt = model.TimeStep().
  explicit QuadrotorDynamics(const VehicleModel& model);

  /// Advances `state` by one step.
  void Step(const VehicleInputs& inputs, VehicleState* state) const;
  /// ComputeAcceleration(model, inputs, state), bit for bit.
  Eigen::Vector3d Acceleration(const VehicleInputs& inputs, const VehicleState& state) const;

  const VehicleModel& model() const { return model_; }
  double time_step_s() const { return dt_s_; }  ///< dt [s].

 private:
  const VehicleModel& model_;
  double dt_s_;
  DynamicsConstants constants_;
};

/// QuadrotorDynamics(model).Step(inputs, state): one step dt = model.TimeStep().
void Step(const VehicleModel& model, const VehicleInputs& inputs, VehicleState* state);

/// QuadrotorDynamics(model, dt_s).Step(inputs, state), for convergence studies.
void StepWithTimeStep(const VehicleModel& model, const VehicleInputs& inputs, double dt_s, VehicleState* state);

/// Specific force the accelerometer senses, body FLU [m/s^2]:
/// R^T (v' + g e_z). Equals [0, 0, g] at hover.
Eigen::Vector3d SpecificForceBody(const VehicleModel& model, const VehicleState& state,
                                  const Eigen::Vector3d& acceleration_m_s2);

}  // namespace ridgeline::vehicle
