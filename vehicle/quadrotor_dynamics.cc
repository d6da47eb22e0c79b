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
  flat.segment<4>(6) << state.attitude.w(), state.attitude.x(), state.attitude.y(),
      state.attitude.z();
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

FlatState FlatDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                         const FlatState& flat) {
  VehicleState state;
  Unflatten(flat, &state);
  // RK4 stages see an unnormalised quaternion; R(q) must use the unit one.
  const VehicleStateDerivative derivative = ComputeDerivative(model, inputs, state);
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
  allocation << ct, ct, ct, ct,
                -a * ct, a * ct, a * ct, -a * ct,
                -a * ct, a * ct, -a * ct, a * ct,
                -cm, -cm, cm, cm;
  return allocation;
}

Eigen::Vector4d RotorWrench(const VehicleModel& model,
                            const std::array<double, 4>& motor_speed_rad_s) {
  Eigen::Vector4d squared;
  for (int i = 0; i < 4; ++i) squared[i] = motor_speed_rad_s[i] * motor_speed_rad_s[i];
  return AllocationMatrix(model) * squared;
}

VehicleStateDerivative ComputeDerivative(const VehicleModel& model, const VehicleInputs& inputs,
                                         const VehicleState& state) {
  VehicleStateDerivative derivative;
  const Eigen::Quaterniond unit = state.attitude.normalized();
  const Eigen::Matrix3d rotation = unit.toRotationMatrix();
  const Eigen::Vector4d wrench = RotorWrench(model, state.motor_speed_rad_s);

  derivative.velocity_m_s = state.velocity_m_s;
  derivative.acceleration_m_s2 =
      (rotation.col(2) * wrench[0] + inputs.external_force_n) / model.mass_kg -
      Eigen::Vector3d(0.0, 0.0, model.gravity_m_s2);

  const Eigen::Vector3d& omega = state.angular_velocity_rad_s;
  const Eigen::Quaterniond omega_quaternion(0.0, omega.x(), omega.y(), omega.z());
  const Eigen::Quaterniond q_dot = state.attitude * omega_quaternion;
  derivative.attitude_rate << 0.5 * q_dot.w(), 0.5 * q_dot.x(), 0.5 * q_dot.y(), 0.5 * q_dot.z();

  const Eigen::Vector3d inertia(model.inertia_xx_kg_m2, model.inertia_yy_kg_m2,
                                model.inertia_zz_kg_m2);
  const Eigen::Vector3d momentum = inertia.cwiseProduct(omega);
  const Eigen::Vector3d torque = wrench.tail<3>() + inputs.external_torque_n_m - omega.cross(momentum);
  derivative.angular_acceleration_rad_s2 = torque.cwiseQuotient(inertia);

  for (int i = 0; i < 4; ++i) {
    const double command = std::clamp(inputs.motor_speed_command_rad_s[i],
                                      model.motor_speed_min_rad_s, model.motor_speed_max_rad_s);
    derivative.motor_acceleration_rad_s2[i] =
        (command - state.motor_speed_rad_s[i]) / model.motor_time_constant_s;
  }
  return derivative;
}

void StepWithTimeStep(const VehicleModel& model, const VehicleInputs& inputs, double dt_s,
                      VehicleState* state) {
  const FlatState x = Flatten(*state);
  const FlatState k1 = FlatDerivative(model, inputs, x);
  const FlatState k2 = FlatDerivative(model, inputs, x + 0.5 * dt_s * k1);
  const FlatState k3 = FlatDerivative(model, inputs, x + 0.5 * dt_s * k2);
  const FlatState k4 = FlatDerivative(model, inputs, x + dt_s * k3);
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
                                  const VehicleStateDerivative& derivative) {
  const Eigen::Vector3d world =
      derivative.acceleration_m_s2 + Eigen::Vector3d(0.0, 0.0, model.gravity_m_s2);
  return state.attitude.conjugate() * world;
}

}  // namespace ridgeline::vehicle
