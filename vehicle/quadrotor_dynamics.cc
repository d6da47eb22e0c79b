#include "vehicle/quadrotor_dynamics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ridgeline::vehicle {
namespace {

/// State as a flat vector for RK4: p(3) v(3) q(4: w x y z) omega(3) Omega(4).
using FlatState = Eigen::Matrix<double, 17, 1>;

FlatState Flatten(const VehicleState& state) {
  FlatState flat;
  flat.segment<3>(0) = state.position_m;
  flat.segment<3>(3) = state.velocity_m_s;
  flat.segment<4>(6) << state.attitude.w(), state.attitude.x(), state.attitude.y(), state.attitude.z();
  flat.segment<3>(10) = state.angular_velocity_rad_s;
  for (int i = 0; i < 4; ++i) flat[13 + i] = state.motor_speed_rad_s[i];
  return flat;
}

void Unflatten(const FlatState& flat, VehicleState* state) {
  state->position_m = flat.segment<3>(0);
  state->velocity_m_s = flat.segment<3>(3);
  state->attitude = Eigen::Quaterniond(flat[6], flat[7], flat[8], flat[9]);
  state->angular_velocity_rad_s = flat.segment<3>(10);
  for (int i = 0; i < 4; ++i) state->motor_speed_rad_s[i] = flat[13 + i];
}

/// What stays fixed over one step's four RK4 stages (inputs are held over the
/// step): computed once per step instead of once per stage, with the same
/// operations, so the result is bit-identical.
struct StepConstants {
  Eigen::Matrix4d allocation;
  std::array<double, 4> ground_effect_factor;
  bool has_airframe_drag;
};

StepConstants ComputeStepConstants(const VehicleModel& model, const VehicleInputs& inputs) {
  StepConstants constants;
  constants.allocation = AllocationMatrix(model);
  for (int i = 0; i < 4; ++i) {
    constants.ground_effect_factor[i] = GroundEffectFactor(model, inputs.rotor_height_above_surface_m[i]);
  }
  constants.has_airframe_drag = HasAirframeDrag(model);
  return constants;
}

Eigen::Vector4d RotorWrenchWithEffects(const VehicleModel& model, const StepConstants& constants,
                                       const VehicleState& state) {
  Eigen::Vector4d thrust_squared;
  Eigen::Vector4d torque_squared;
  const bool failed = model.failed_motor > 0 && state.time_s >= model.motor_failure_time_s;
  for (int i = 0; i < 4; ++i) {
    const double squared = state.motor_speed_rad_s[i] * state.motor_speed_rad_s[i];
    const double health = failed && model.failed_motor == i + 1 ? model.failed_motor_thrust_scale : 1.0;
    torque_squared[i] = squared * health;
    thrust_squared[i] = squared * health * constants.ground_effect_factor[i];
  }
  Eigen::Vector4d wrench = constants.allocation * thrust_squared;
  wrench[3] = (constants.allocation * torque_squared)[3];
  return wrench;
}

/// World acceleration v' [m/s^2] under the collective thrust `thrust_n` [N]
/// along the body z axis of `rotation` (R(q) of the unit quaternion).
Eigen::Vector3d Acceleration(const VehicleModel& model, const VehicleInputs& inputs, const StepConstants& constants,
                             const VehicleState& state, const Eigen::Matrix3d& rotation, double thrust_n) {
  Eigen::Vector3d force = rotation.col(2) * thrust_n + inputs.external_force_n;
  if (constants.has_airframe_drag) force += rotation * AirframeDragBody(model, inputs, state, rotation);
  return force / model.mass_kg - Eigen::Vector3d(0.0, 0.0, model.gravity_m_s2);
}

VehicleStateDerivative ComputeDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                                         const StepConstants& constants, const VehicleState& state) {
  VehicleStateDerivative derivative;
  const Eigen::Quaterniond unit = state.attitude.normalized();
  const Eigen::Matrix3d rotation = unit.toRotationMatrix();
  const Eigen::Vector4d wrench = RotorWrenchWithEffects(model, constants, state);

  derivative.velocity_m_s = state.velocity_m_s;
  derivative.acceleration_m_s2 = Acceleration(model, inputs, constants, state, rotation, wrench[0]);

  const Eigen::Vector3d& omega = state.angular_velocity_rad_s;
  const Eigen::Quaterniond omega_quaternion(0.0, omega.x(), omega.y(), omega.z());
  const Eigen::Quaterniond q_dot = state.attitude * omega_quaternion;
  derivative.attitude_rate << 0.5 * q_dot.w(), 0.5 * q_dot.x(), 0.5 * q_dot.y(), 0.5 * q_dot.z();

  const Eigen::Vector3d inertia(model.inertia_xx_kg_m2, model.inertia_yy_kg_m2, model.inertia_zz_kg_m2);
  const Eigen::Vector3d momentum = inertia.cwiseProduct(omega);
  const Eigen::Vector3d torque = wrench.tail<3>() + inputs.external_torque_n_m - omega.cross(momentum);
  derivative.angular_acceleration_rad_s2 = torque.cwiseQuotient(inertia);

  for (int i = 0; i < 4; ++i) {
    const double command =
        std::clamp(inputs.motor_speed_command_rad_s[i], model.motor_speed_min_rad_s, model.motor_speed_max_rad_s);
    const bool slowing = command < state.motor_speed_rad_s[i] && model.motor_spin_down_time_constant_s > 0.0;
    const double time_constant = slowing ? model.motor_spin_down_time_constant_s : model.motor_time_constant_s;
    derivative.motor_acceleration_rad_s2[i] = (command - state.motor_speed_rad_s[i]) / time_constant;
  }
  return derivative;
}

FlatState FlatDerivative(const VehicleModel& model, const VehicleInputs& inputs, const StepConstants& constants,
                         const FlatState& flat, double time_s) {
  VehicleState state;
  Unflatten(flat, &state);
  state.time_s = time_s;
  // RK4 stages see an unnormalised quaternion; R(q) must use the unit one.
  const VehicleStateDerivative derivative = ComputeDerivative(model, inputs, constants, state);
  FlatState result;
  result.segment<3>(0) = derivative.velocity_m_s;
  result.segment<3>(3) = derivative.acceleration_m_s2;
  result.segment<4>(6) = derivative.attitude_rate;
  result.segment<3>(10) = derivative.angular_acceleration_rad_s2;
  for (int i = 0; i < 4; ++i) result[13 + i] = derivative.motor_acceleration_rad_s2[i];
  return result;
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
  const double ratio = std::max(rotor_height_m / model.rotor_radius_m, model.ground_effect_min_height_ratio);
  const double term = 1.0 / (4.0 * ratio);
  return 1.0 / (1.0 - term * term);
}

bool HasAirframeDrag(const VehicleModel& model) {
  for (int axis = 0; axis < 3; ++axis) {
    if (model.drag_linear_n_s_m[axis] != 0.0 || model.drag_quadratic_n_s2_m2[axis] != 0.0) return true;
  }
  return model.rotor_drag_coefficient != 0.0;
}

Eigen::Vector3d AirframeDragBody(const VehicleModel& model, const VehicleInputs& inputs, const VehicleState& state,
                                 const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d air_body = rotation.transpose() * (state.velocity_m_s - inputs.wind_velocity_m_s);
  Eigen::Vector3d force;
  for (int axis = 0; axis < 3; ++axis) {
    force[axis] = -model.drag_linear_n_s_m[axis] * air_body[axis] -
                  model.drag_quadratic_n_s2_m2[axis] * std::abs(air_body[axis]) * air_body[axis];
  }
  if (model.rotor_drag_coefficient != 0.0) {
    double speed_sum = 0.0;
    for (const double speed : state.motor_speed_rad_s) speed_sum += speed;
    force.x() -= model.rotor_drag_coefficient * speed_sum * air_body.x();
    force.y() -= model.rotor_drag_coefficient * speed_sum * air_body.y();
  }
  return force;
}

Eigen::Vector4d RotorWrenchWithEffects(const VehicleModel& model, const VehicleInputs& inputs,
                                       const VehicleState& state) {
  return RotorWrenchWithEffects(model, ComputeStepConstants(model, inputs), state);
}

std::array<Eigen::Vector3d, 4> RotorPositionsBody(const VehicleModel& model) {
  const double a = model.arm_length_m * std::numbers::sqrt2 / 2.0;
  return {Eigen::Vector3d(a, -a, 0.0), Eigen::Vector3d(-a, a, 0.0), Eigen::Vector3d(a, a, 0.0),
          Eigen::Vector3d(-a, -a, 0.0)};
}

VehicleStateDerivative ComputeDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                                         const VehicleState& state) {
  return ComputeDerivative(model, inputs, ComputeStepConstants(model, inputs), state);
}

Eigen::Vector3d ComputeAcceleration(const VehicleModel& model, const VehicleInputs& inputs, const VehicleState& state) {
  const StepConstants constants = ComputeStepConstants(model, inputs);
  const Eigen::Matrix3d rotation = state.attitude.normalized().toRotationMatrix();
  const Eigen::Vector4d wrench = RotorWrenchWithEffects(model, constants, state);
  return Acceleration(model, inputs, constants, state, rotation, wrench[0]);
}

void StepWithTimeStep(const VehicleModel& model, const VehicleInputs& inputs, double dt_s, VehicleState* state) {
  const FlatState x = Flatten(*state);
  const double t = state->time_s;
  const StepConstants constants = ComputeStepConstants(model, inputs);
  const FlatState k1 = FlatDerivative(model, inputs, constants, x, t);
  const FlatState k2 = FlatDerivative(model, inputs, constants, x + 0.5 * dt_s * k1, t + 0.5 * dt_s);
  const FlatState k3 = FlatDerivative(model, inputs, constants, x + 0.5 * dt_s * k2, t + 0.5 * dt_s);
  const FlatState k4 = FlatDerivative(model, inputs, constants, x + dt_s * k3, t + dt_s);
  const FlatState next = x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  const double time = state->time_s + dt_s;
  Unflatten(next, state);
  state->time_s = time;
  state->attitude.normalize();
  for (double& speed : state->motor_speed_rad_s) speed = std::max(speed, 0.0);
}

void Step(const VehicleModel& model, const VehicleInputs& inputs, VehicleState* state) {
  StepWithTimeStep(model, inputs, model.TimeStep(), state);
}

Eigen::Vector3d SpecificForceBody(const VehicleModel& model, const VehicleState& state,
                                  const Eigen::Vector3d& acceleration_m_s2) {
  const Eigen::Vector3d world = acceleration_m_s2 + Eigen::Vector3d(0.0, 0.0, model.gravity_m_s2);
  return state.attitude.conjugate() * world;
}

}  // namespace ridgeline::vehicle
