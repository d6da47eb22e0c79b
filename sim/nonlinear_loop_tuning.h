#pragma once
/// @file
/// The paper's attenuation-curve method (Table 2) and Ziegler-Nichols, run
/// as closed-loop experiments on the nonlinear 6-DOF vehicle instead of the
/// linear G_v(s), G_h(s) of gnc/height_loop_analysis.h.
///
/// One experiment is a rig flight (sim::Flight with a FlightRig, so the same
/// staged step as a mission): the vehicle hovers level at rest over flat
/// ground at `hover_clearance_m`, trimmed (the hover thrust and the rotor
/// speeds carry m g including ground effect at that height, so no constant
/// force biases the final value); at t = 0 the setpoint of the loop under
/// tuning steps (by `step_size`, or by the step whose first thrust kick is
/// `thrust_step_fraction` of the hover thrust, so that every gain is flown in
/// the same small-signal range); every physics step (1 kHz by default; the
/// rig's IMU runs at the physics rate) the attitude loop holds level attitude
/// on the true attitude and body rates, the controller under tuning forms the
/// collective thrust, the allocator turns thrust and torques into rotor
/// commands and vehicle::Step advances the state (motor lag, rotor speed
/// limits, thrust = cT Omega^2, ground effect when the model has it). The
/// loop is fed the TRUE height above ground, vertical velocity and vertical
/// acceleration (no sensor noise, no estimator), so the experiment measures
/// the plant and the controller, not the sensors. The loops:
///  - inner: u = K (w_set - w), thrust = m g + K_thrust u (P-only velocity loop);
///  - outer: gnc::CascadeHeightController with outer gains {K, 0, 0} around
///    the given inner gains (derivative on the measured acceleration);
///  - single: gnc::SingleLoopHeightController with gains {K, 0, 0}.
/// The recorded response is y = (w or h - h_0) / step (unit step, y_f = 1).

#include <vector>

#include "core/field_error.h"
#include "gnc/attitude_controller.h"
#include "gnc/cascade_height_controller.h"
#include "gnc/control_allocator.h"
#include "gnc/height_loop_analysis.h"
#include "gnc/transfer_function.h"
#include "sim/flight_world.h"
#include "sim/scenario_spec.h"
#include "vehicle/vehicle_model.h"

namespace ridgeline::sim {

/// How the experiments are flown.
struct NonlinearTuningConfig {
  /// Hover height above the flat ground [m] (5 m: ground effect below 0.01% of thrust).
  double hover_clearance_m = 5.0;
  /// Setpoint step: [m/s] for the inner loop, [m] for the single and outer
  /// loops; 0 = sized per experiment by thrust_step_fraction.
  double step_size = 0.0;
  /// When step_size is 0: the step is chosen so that the controller's first
  /// thrust change, K_thrust u(0+), is this fraction of the hover thrust m g
  /// (u(0+) = K step for the inner and single loops, Kp1 K step for the
  /// outer); 2% keeps thrust = cT Omega^2 within 1% of its linearisation [-].
  double thrust_step_fraction = 0.02;
  /// Experiment length in periods of the linear model's least-damped
  /// oscillation at the same gain [-].
  double periods = 10.0;
  double min_duration_s = 2.0;   ///< Shortest experiment [s].
  double max_duration_s = 60.0;  ///< Longest experiment [s].
  double lowest_gain = 1e-4;     ///< Start of the gain scan when the linear model gives no seed [-].
  double highest_gain = 100.0;   ///< End of the gain scan [-].
  double gain_tolerance = 1e-4;  ///< Relative width at which the bisection on log K stops [-].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("hover_clearance_m", hover_clearance_m);
    visitor.Optional("step_size", step_size);
    visitor.Optional("thrust_step_fraction", thrust_step_fraction);
    visitor.Optional("periods", periods);
    visitor.Optional("min_duration_s", min_duration_s);
    visitor.Optional("max_duration_s", max_duration_s);
    visitor.Optional("lowest_gain", lowest_gain);
    visitor.Optional("highest_gain", highest_gain);
    visitor.Optional("gain_tolerance", gain_tolerance);
  }
  FieldErrors Validate() const;
};

/// The vehicle and the fixed parts of the GNC the experiments fly.
struct NonlinearTuningPlant {
  vehicle::VehicleModel vehicle;           ///< 6-DOF model (a spec's `vehicle`).
  gnc::AttitudeControllerConfig attitude;  ///< Attitude loop holding level.
  gnc::SaturationPriority mixer = gnc::SaturationPriority::kClip;
  double thrust_gain_n = 1542.0;  ///< K: thrust per unit u [N].
  gnc::TuningLoop loop = gnc::TuningLoop::kInner;
  /// Inner gains and velocity-setpoint limits used when tuning the outer loop.
  gnc::CascadeHeightConfig cascade;

  /// The paper's G_v, G_h parameters of this vehicle linearised at hover:
  /// K = thrust_gain_n, m = vehicle.mass_kg, Tm = vehicle.motor_time_constant_s.
  gnc::VerticalPlantParameters Linearised() const;
  /// The linear model of the loop under tuning (gnc::TuningPlant of Linearised()).
  gnc::TransferFunction LinearTuningPlant() const;
};

/// One P-only step experiment.
struct ProportionalExperiment {
  double gain = 0.0;                 ///< K flown [-].
  double duration_s = 0.0;           ///< Simulated time after the step [s].
  double step = 0.0;                 ///< Setpoint step flown [m/s or m].
  gnc::StepResponse response;        ///< y = output / step at 1 / integration_rate_hz, y_f = 1.
  gnc::StepResponseMetrics metrics;  ///< gnc::ComputeStepMetrics(response) (decay ratio as the linear method).
  /// Per-cycle ratio of successive peak-to-peak amplitudes, geometric mean
  /// over the experiment (< 1 decaying, 1 sustained, > 1 growing); 0 when
  /// the response has fewer than three extrema (no oscillation).
  double cycle_amplitude_ratio = 0.0;
  double cycle_period_s = 0.0;  ///< Mean time between successive maxima [s]; 0 without.
  /// True when the thrust command hit the controller's limits or a rotor its
  /// speed limit (the loop was not linear).
  bool motor_saturated = false;
  bool diverged = false;  ///< |y| exceeded 50 or the vehicle fell below 0.5 m: stopped early.
};

/// The rig the experiments of one plant and config fly in: its scenario and
/// flat world, built once.
class VehicleTuningRig {
 public:
  /// `plant` and `config` valid (NonlinearTuningConfig::Validate, a validated spec's vehicle).
  VehicleTuningRig(const NonlinearTuningPlant& plant, const NonlinearTuningConfig& config);
  /// Flies one P-only experiment at gain `gain` (duration from the linear
  /// model's least-damped oscillation, see NonlinearTuningConfig::periods).
  ProportionalExperiment Fly(double gain) const;

 private:
  NonlinearTuningPlant plant_;
  NonlinearTuningConfig config_;
  ScenarioSpec scenario_;
  FlightWorld world_;
};

/// VehicleTuningRig(plant, config).Fly(gain).
ProportionalExperiment RunProportionalExperiment(const NonlinearTuningPlant& plant, const NonlinearTuningConfig& config,
                                                 double gain);

/// Attenuation-curve method on the nonlinear vehicle.
struct NonlinearAttenuationResult {
  gnc::AttenuationTuning tuning;  ///< K_s, decay ratio, T_s, t_r and Table 2 gains, as the linear method.
  gnc::AttenuationTuning linear;  ///< The same method on LinearTuningPlant().
  int experiments = 0;            ///< Experiments flown.
  bool motor_saturated = false;   ///< The experiment at K_s saturated a rotor.
};

/// Scans K upwards (from half the linear K_s, else from lowest_gain, by
/// x1.25) until the decay ratio of the step response (second over first
/// overshoot, gnc::ComputeStepMetrics) reaches `target_decay_ratio`, then
/// bisects on log K; Table 2 from the experiment at K_s. Not found, with
/// the reason, when the loop loses stability first, the ratio jumps past
/// the target by more than 5%, or no K up to highest_gain reaches it.
NonlinearAttenuationResult TuneByAttenuationOnVehicle(const NonlinearTuningPlant& plant,
                                                      const NonlinearTuningConfig& config,
                                                      double target_decay_ratio = 0.25);

/// Ziegler-Nichols (ultimate sensitivity) on the nonlinear vehicle.
struct NonlinearZieglerNicholsResult {
  gnc::ZieglerNicholsTuning tuning;  ///< K_u, T_u and the classic table.
  gnc::ZieglerNicholsTuning linear;  ///< Analytic K_u, T_u of LinearTuningPlant().
  int experiments = 0;
  double cycle_amplitude_ratio = 0.0;  ///< Of the last stable experiment (just below K_u) [-].
  bool motor_saturated = false;        ///< The experiment just below K_u saturated a rotor.
};

/// Finds the gain of sustained oscillation by bisection on log K of the
/// per-cycle amplitude ratio crossing 1 (scan from half the linear K_u,
/// else from lowest_gain, by x1.25 up to highest_gain); T_u is the mean
/// period between maxima of the experiment just below K_u.
NonlinearZieglerNicholsResult TuneByZieglerNicholsOnVehicle(const NonlinearTuningPlant& plant,
                                                            const NonlinearTuningConfig& config);

}  // namespace ridgeline::sim
