#include "vehicle/quadrotor_dynamics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ridgeline::vehicle {
namespace {

/// Rigid-body state as a flat vector for RK4: p(3) v(3) q(4: w x y z) omega(3).
/// The motor speeds are not in it: their lag is integrated exactly (MotorLag).
using FlatState = Eigen::Matrix<double, 13, 1>;

FlatState Flatten(const VehicleState& state) {
  FlatState flat;
  flat.segment<3>(0) = state.position_m;
  flat.segment<3>(3) = state.velocity_m_s;
  flat.segment<4>(6) << state.attitude.w(), state.attitude.x(), state.attitude.y(), state.attitude.z();
  flat.segment<3>(10) = state.angular_velocity_rad_s;
  return flat;
}

void Unflatten(const FlatState& flat, VehicleState* state) {
  state->position_m = flat.segment<3>(0);
  state->velocity_m_s = flat.segment<3>(3);
  state->attitude = Eigen::Quaterniond(flat[6], flat[7], flat[8], flat[9]);
  state->angular_velocity_rad_s = flat.segment<3>(10);
}

/// The motor speeds of one step at its half and its end. With the command c
/// held over the step, Omega' = (c - Omega) / Tm has the exact solution
/// Omega(s) = c + (Omega_0 - c) exp(-s / Tm); Omega approaches c without
/// crossing it, so whether a motor slows (and Tm is the spin-down constant)
/// is decided once for the step.
struct MotorLag {
  std::array<double, 4> half_rad_s;
  std::array<double, 4> end_rad_s;
};

/// Rotor i's command clamped to [Omega_min, Omega_max] [rad/s].
double ClampedCommand(const VehicleModel& model, const VehicleInputs& inputs, int i) {
  return std::clamp(inputs.motor_speed_command_rad_s[i], model.motor_speed_min_rad_s, model.motor_speed_max_rad_s);
}

MotorLag IntegrateMotorLag(const VehicleModel& model, const DynamicsConstants& constants, const VehicleInputs& inputs,
                           const std::array<double, 4>& start_rad_s) {
  MotorLag lag;
  for (int i = 0; i < 4; ++i) {
    const double command = ClampedCommand(model, inputs, i);
    const double offset = start_rad_s[i] - command;
    const bool slowing = offset > 0.0;
    lag.half_rad_s[i] = command + offset * (slowing ? constants.spin_down_decay_half : constants.spin_up_decay_half);
    lag.end_rad_s[i] = command + offset * (slowing ? constants.spin_down_decay_end : constants.spin_up_decay_end);
  }
  return lag;
}

/// Body-frame drag [N] at the body-frame air velocity `air_body` [m/s] with
/// the rotor speeds summing to `speed_sum_rad_s` (AirframeDragBody).
Eigen::Vector3d DragOfAirVelocity(const VehicleModel& model, const Eigen::Vector3d& air_body, double speed_sum_rad_s) {
  Eigen::Vector3d force;
  for (int axis = 0; axis < 3; ++axis) {
    force[axis] = -model.drag_linear_n_s_m[axis] * air_body[axis] -
                  model.drag_quadratic_n_s2_m2[axis] * std::abs(air_body[axis]) * air_body[axis];
  }
  if (model.rotor_drag_coefficient != 0.0) {
    force.x() -= model.rotor_drag_coefficient * speed_sum_rad_s * air_body.x();
    force.y() -= model.rotor_drag_coefficient * speed_sum_rad_s * air_body.y();
  }
  return force;
}

/// What stays fixed over one step's four RK4 stages (inputs are held over the
/// step): the model's constants and each rotor's ground-effect factor.
struct StepConstants {
  const DynamicsConstants* model;
  std::array<double, 4> ground_effect_factor;
};

StepConstants ComputeStepConstants(const VehicleModel& model, const DynamicsConstants& dynamics,
                                   const VehicleInputs& inputs) {
  StepConstants constants;
  constants.model = &dynamics;
  for (int i = 0; i < 4; ++i) {
    constants.ground_effect_factor[i] = GroundEffectFactor(model, inputs.rotor_height_above_surface_m[i]);
  }
  return constants;
}

Eigen::Vector4d RotorWrenchAt(const VehicleModel& model, const StepConstants& constants,
                              const std::array<double, 4>& motor_speed_rad_s, double time_s) {
  Eigen::Vector4d thrust_squared;
  Eigen::Vector4d torque_squared;
  const bool failed = model.failed_motor > 0 && time_s >= model.motor_failure_time_s;
  for (int i = 0; i < 4; ++i) {
    const double squared = motor_speed_rad_s[i] * motor_speed_rad_s[i];
    const double health = failed && model.failed_motor == i + 1 ? model.failed_motor_thrust_scale : 1.0;
    torque_squared[i] = squared * health;
    thrust_squared[i] = squared * health * constants.ground_effect_factor[i];
  }
  Eigen::Vector4d wrench = constants.model->allocation * thrust_squared;
  wrench[3] = 0.0;
  for (int i = 0; i < 4; ++i) wrench[3] += constants.model->allocation(3, i) * torque_squared[i];
  return wrench;
}

/// What the rotors give at one time: the wrench with its effects and the
/// rotor-speed sum for rotor drag (RK4 stages 2 and 3 share theirs).
struct RotorStage {
  Eigen::Vector4d wrench;
  double speed_sum_rad_s;
};

RotorStage ComputeRotorStage(const VehicleModel& model, const StepConstants& constants,
                             const std::array<double, 4>& motor_speed_rad_s, double time_s) {
  RotorStage stage;
  stage.wrench = RotorWrenchAt(model, constants, motor_speed_rad_s, time_s);
  stage.speed_sum_rad_s = 0.0;
  for (const double speed : motor_speed_rad_s) stage.speed_sum_rad_s += speed;
  return stage;
}

/// World acceleration v' [m/s^2] at `velocity` [m/s] with the body z axis of
/// `rotation` (R(q) of the unit quaternion) under the rotors of `rotors`.
Eigen::Vector3d Acceleration(const VehicleModel& model, const VehicleInputs& inputs, const StepConstants& constants,
                             const Eigen::Matrix3d& rotation, const Eigen::Vector3d& velocity,
                             const RotorStage& rotors) {
  Eigen::Vector3d force = rotation.col(2) * rotors.wrench[0] + inputs.external_force_n;
  if (constants.model->has_airframe_drag) {
    const Eigen::Vector3d air_body = rotation.transpose() * (velocity - inputs.wind_velocity_m_s);
    force += rotation * DragOfAirVelocity(model, air_body, rotors.speed_sum_rad_s);
  }
  return force * constants.model->inverse_mass_1_kg - Eigen::Vector3d(0.0, 0.0, model.gravity_m_s2);
}

/// The rigid body's derivative at the flat state `x` with the rotors of
/// `rotors`: p' = v, v' (Acceleration), q' = 1/2 q (x) [0, omega],
/// omega' = I^-1 (tau - omega x I omega). Forced inline: the compiler then
/// schedules the four RK4 stages as one body.
[[gnu::always_inline]] inline FlatState FlatDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                                                       const StepConstants& constants, const FlatState& x,
                                                       const RotorStage& rotors) {
  // RK4 stages see an unnormalised quaternion; R(q) must use the unit one.
  const Eigen::Quaterniond attitude(x[6], x[7], x[8], x[9]);
  const Eigen::Matrix3d rotation = attitude.normalized().toRotationMatrix();
  const Eigen::Vector3d velocity = x.segment<3>(3);
  const Eigen::Vector3d omega = x.segment<3>(10);

  FlatState derivative;
  derivative.segment<3>(0) = velocity;
  derivative.segment<3>(3) = Acceleration(model, inputs, constants, rotation, velocity, rotors);
  const Eigen::Quaterniond q_dot = attitude * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  derivative.segment<4>(6) << 0.5 * q_dot.w(), 0.5 * q_dot.x(), 0.5 * q_dot.y(), 0.5 * q_dot.z();
  const Eigen::Vector3d inertia(model.inertia_xx_kg_m2, model.inertia_yy_kg_m2, model.inertia_zz_kg_m2);
  const Eigen::Vector3d torque =
      rotors.wrench.tail<3>() + inputs.external_torque_n_m - omega.cross(inertia.cwiseProduct(omega));
  derivative.segment<3>(10) = torque.cwiseProduct(constants.model->inverse_inertia_1_kg_m2);
  return derivative;
}

}  // namespace

Eigen::Matrix4d AllocationMatrix(const VehicleModel& model) {
  const double a = model.arm_length_m * std::numbers::sqrt2 / 2.0;
  const double ct = model.thrust_coefficient;
  const double cm = model.drag_torque_coefficient;
  Eigen::Matrix4d allocation;
  allocation << ct, ct, ct, ct, -a * ct, a * ct, a * ct, -a * ct, -a * ct, a * ct, -a * ct, a * ct, -cm, -cm, cm, cm;
  return allocation;
}

Eigen::Vector4d RotorWrench(const VehicleModel& model, const std::array<double, 4>& motor_speed_rad_s) {
  Eigen::Vector4d squared;
  for (int i = 0; i < 4; ++i) squared[i] = motor_speed_rad_s[i] * motor_speed_rad_s[i];
  return AllocationMatrix(model) * squared;
}

double GroundEffectFactor(const VehicleModel& model, double rotor_height_m) {
  if (!model.ground_effect) return 1.0;
  // 1 / (1 - (R / 4z)^2) = 16 z^2 / (16 z^2 - R^2): one division.
  const double height = std::max(rotor_height_m, model.ground_effect_min_height_ratio * model.rotor_radius_m);
  const double sixteen_z_squared = 16.0 * height * height;
  return sixteen_z_squared / (sixteen_z_squared - model.rotor_radius_m * model.rotor_radius_m);
}

bool HasAirframeDrag(const VehicleModel& model) {
  for (int axis = 0; axis < 3; ++axis) {
    if (model.drag_linear_n_s_m[axis] != 0.0 || model.drag_quadratic_n_s2_m2[axis] != 0.0) return true;
  }
  return model.rotor_drag_coefficient != 0.0;
}

Eigen::Vector3d AirframeDragBody(const VehicleModel& model, const VehicleInputs& inputs, const VehicleState& state,
                                 const Eigen::Matrix3d& rotation) {
  double speed_sum = 0.0;
  for (const double speed : state.motor_speed_rad_s) speed_sum += speed;
  return DragOfAirVelocity(model, rotation.transpose() * (state.velocity_m_s - inputs.wind_velocity_m_s), speed_sum);
}

Eigen::Vector4d RotorWrenchWithEffects(const VehicleModel& model, const VehicleInputs& inputs,
                                       const VehicleState& state) {
  const DynamicsConstants dynamics = ComputeDynamicsConstants(model, model.TimeStep());
  return RotorWrenchAt(model, ComputeStepConstants(model, dynamics, inputs), state.motor_speed_rad_s, state.time_s);
}

std::array<Eigen::Vector3d, 4> RotorPositionsBody(const VehicleModel& model) {
  const double a = model.arm_length_m * std::numbers::sqrt2 / 2.0;
  return {Eigen::Vector3d(a, -a, 0.0), Eigen::Vector3d(-a, a, 0.0), Eigen::Vector3d(a, a, 0.0),
          Eigen::Vector3d(-a, -a, 0.0)};
}

DynamicsConstants ComputeDynamicsConstants(const VehicleModel& model, double dt_s) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("quadrotor dynamics: the time step must be > 0 s");
  DynamicsConstants constants;
  constants.allocation = AllocationMatrix(model);
  constants.inverse_mass_1_kg = 1.0 / model.mass_kg;
  constants.inverse_inertia_1_kg_m2 =
      Eigen::Vector3d(1.0 / model.inertia_xx_kg_m2, 1.0 / model.inertia_yy_kg_m2, 1.0 / model.inertia_zz_kg_m2);
  constants.has_airframe_drag = HasAirframeDrag(model);
  const double spin_down_s =
      model.motor_spin_down_time_constant_s > 0.0 ? model.motor_spin_down_time_constant_s : model.motor_time_constant_s;
  constants.spin_up_decay_half = std::exp(-0.5 * dt_s / model.motor_time_constant_s);
  constants.spin_up_decay_end = std::exp(-dt_s / model.motor_time_constant_s);
  constants.spin_down_decay_half = std::exp(-0.5 * dt_s / spin_down_s);
  constants.spin_down_decay_end = std::exp(-dt_s / spin_down_s);
  return constants;
}

QuadrotorDynamics::QuadrotorDynamics(const VehicleModel& model, double dt_s)
    : model_(model), dt_s_(dt_s), constants_(ComputeDynamicsConstants(model, dt_s)) {}

QuadrotorDynamics::QuadrotorDynamics(const VehicleModel& model) : QuadrotorDynamics(model, model.TimeStep()) {}

Eigen::Vector3d QuadrotorDynamics::Acceleration(const VehicleInputs& inputs, const VehicleState& state) const {
  const StepConstants constants = ComputeStepConstants(model_, constants_, inputs);
  const Eigen::Matrix3d rotation = state.attitude.normalized().toRotationMatrix();
  const RotorStage rotors = ComputeRotorStage(model_, constants, state.motor_speed_rad_s, state.time_s);
  return vehicle::Acceleration(model_, inputs, constants, rotation, state.velocity_m_s, rotors);
}

void QuadrotorDynamics::Step(const VehicleInputs& inputs, VehicleState* state) const {
  const double dt_s = dt_s_;
  const FlatState x = Flatten(*state);
  const double t = state->time_s;
  const StepConstants constants = ComputeStepConstants(model_, constants_, inputs);
  const MotorLag lag = IntegrateMotorLag(model_, constants_, inputs, state->motor_speed_rad_s);
  const RotorStage start = ComputeRotorStage(model_, constants, state->motor_speed_rad_s, t);
  const RotorStage half = ComputeRotorStage(model_, constants, lag.half_rad_s, t + 0.5 * dt_s);
  const RotorStage end = ComputeRotorStage(model_, constants, lag.end_rad_s, t + dt_s);
  const FlatState k1 = FlatDerivative(model_, inputs, constants, x, start);
  const FlatState k2 = FlatDerivative(model_, inputs, constants, x + 0.5 * dt_s * k1, half);
  const FlatState k3 = FlatDerivative(model_, inputs, constants, x + 0.5 * dt_s * k2, half);
  const FlatState k4 = FlatDerivative(model_, inputs, constants, x + dt_s * k3, end);
  const FlatState next = x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  const double time = state->time_s + dt_s;
  Unflatten(next, state);
  state->time_s = time;
  state->attitude.normalize();
  for (int i = 0; i < 4; ++i) state->motor_speed_rad_s[i] = std::max(lag.end_rad_s[i], 0.0);
}

VehicleStateDerivative ComputeDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                                         const VehicleState& state) {
  const DynamicsConstants dynamics = ComputeDynamicsConstants(model, model.TimeStep());
  const StepConstants constants = ComputeStepConstants(model, dynamics, inputs);
  const RotorStage rotors = ComputeRotorStage(model, constants, state.motor_speed_rad_s, state.time_s);
  const FlatState flat = FlatDerivative(model, inputs, constants, Flatten(state), rotors);
  VehicleStateDerivative derivative;
  derivative.velocity_m_s = flat.segment<3>(0);
  derivative.acceleration_m_s2 = flat.segment<3>(3);
  derivative.attitude_rate = flat.segment<4>(6);
  derivative.angular_acceleration_rad_s2 = flat.segment<3>(10);
  for (int i = 0; i < 4; ++i) {
    const double command = ClampedCommand(model, inputs, i);
    const bool slowing = command < state.motor_speed_rad_s[i] && model.motor_spin_down_time_constant_s > 0.0;
    const double time_constant = slowing ? model.motor_spin_down_time_constant_s : model.motor_time_constant_s;
    derivative.motor_acceleration_rad_s2[i] = (command - state.motor_speed_rad_s[i]) / time_constant;
  }
  return derivative;
}

Eigen::Vector3d ComputeAcceleration(const VehicleModel& model, const VehicleInputs& inputs, const VehicleState& state) {
  return QuadrotorDynamics(model).Acceleration(inputs, state);
}

void StepWithTimeStep(const VehicleModel& model, const VehicleInputs& inputs, double dt_s, VehicleState* state) {
  QuadrotorDynamics(model, dt_s).Step(inputs, state);
}

void Step(const VehicleModel& model, const VehicleInputs& inputs, VehicleState* state) {
  QuadrotorDynamics(model).Step(inputs, state);
}

Eigen::Vector3d SpecificForceBody(const VehicleModel& model, const VehicleState& state,
                                  const Eigen::Vector3d& acceleration_m_s2) {
  const Eigen::Vector3d world = acceleration_m_s2 + Eigen::Vector3d(0.0, 0.0, model.gravity_m_s2);
  return state.attitude.conjugate() * world;
}

}  // namespace ridgeline::vehicle
