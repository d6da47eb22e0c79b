#include "sim/nonlinear_loop_tuning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "gnc/height_controller.h"
#include "gnc/pid_controller.h"
#include "gnc/single_loop_height_controller.h"
#include "sim/flight.h"
#include "vehicle/quadrotor_dynamics.h"
#include "vehicle/vehicle_state.h"

namespace ridgeline::sim {
namespace {

constexpr double kScanFactor = 1.25;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Period of the least-damped oscillatory pole of the linear P-only loop at
/// `gain` (stable or not) [s]; 0 when it has no complex pole.
double LinearOscillationPeriod(const gnc::TransferFunction& plant, double gain) {
  const gnc::TransferFunction closed =
      gnc::CloseLoop(plant, gnc::TransferFunction{{gain}, {1.0}}, gnc::TransferFunction{{0.0}, {1.0}});
  double frequency = 0.0, least_damped = -kInfinity;
  for (const auto& pole : closed.Poles()) {
    if (std::abs(pole.imag()) > 1e-9 && pole.real() > least_damped) {
      least_damped = pole.real();
      frequency = std::abs(pole.imag());
    }
  }
  return frequency > 0.0 ? 2.0 * std::numbers::pi / frequency : 0.0;
}

/// Per-cycle amplitude ratio and mean period of the oscillation in `y`
/// (extrema from the second maximum on, so the step's own transient is left
/// out; least-squares slope of the log peak-to-peak amplitudes against the
/// half-cycle index, which averages out a slow drift of the mean that adds
/// to every other half cycle).
void MeasureCycles(const std::vector<double>& y, double dt, double* ratio, double* period) {
  *ratio = 0.0;
  *period = 0.0;
  std::vector<double> extrema;
  std::vector<std::size_t> maxima;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    const bool is_max = y[i] > y[i - 1] && y[i] >= y[i + 1];
    const bool is_min = y[i] < y[i - 1] && y[i] <= y[i + 1];
    if (is_max) maxima.push_back(i);
    if (maxima.size() >= 2 && (is_max || (is_min && !extrema.empty()))) extrema.push_back(y[i]);
  }
  if (maxima.size() >= 2) {
    *period = static_cast<double>(maxima.back() - maxima.front()) * dt / static_cast<double>(maxima.size() - 1);
  }
  if (extrema.size() < 3) return;
  double sum_j = 0.0, sum_l = 0.0, sum_jj = 0.0, sum_jl = 0.0;
  int count = 0;
  for (std::size_t j = 0; j + 1 < extrema.size(); ++j) {
    const double amplitude = std::abs(extrema[j + 1] - extrema[j]);
    if (!(amplitude > 0.0)) continue;
    const double l = std::log(amplitude);
    sum_j += static_cast<double>(j);
    sum_l += l;
    sum_jj += static_cast<double>(j * j);
    sum_jl += static_cast<double>(j) * l;
    ++count;
  }
  if (count < 2) return;
  const double slope = (count * sum_jl - sum_j * sum_l) / (count * sum_jj - sum_j * sum_j);
  *ratio = std::exp(2.0 * slope);  // two half cycles per cycle
}

/// The inner loop under tuning, P-only on the vertical velocity:
/// u = K (w_set - w), thrust = m g + K_thrust u. Its setpoint is w_set [m/s].
class VelocityProportionalLoop final : public gnc::HeightController {
 public:
  VelocityProportionalLoop(double gain, const gnc::ThrustLimits& limits)
      : limits_(limits), p_(gnc::PidGains{gain, 0.0, 0.0}, limits.min_increment(), limits.max_increment()) {}
  gnc::HeightCommand Update(double velocity_setpoint_m_s, const gnc::HeightEstimate& estimate, double dt_s) override {
    const double u =
        p_.Update(velocity_setpoint_m_s - estimate.vertical_velocity_m_s, estimate.vertical_acceleration_m_s2, dt_s);
    return gnc::MakeHeightCommand(limits_, u, p_.saturated(), velocity_setpoint_m_s);
  }
  std::string name() const override { return "velocity_p"; }

 private:
  gnc::ThrustLimits limits_;
  gnc::PidController p_;
};

/// The scenario of the rig: the plant's vehicle, attitude gains, mixer and
/// thrust gain over flat ground, hovering at rest at hover_clearance_m; the
/// IMU at the physics rate without latency (the loops run every step); no
/// rotor-pinned divergence check (a tuning step may hold a rotor at its limit).
ScenarioSpec RigScenario(const NonlinearTuningPlant& plant, const NonlinearTuningConfig& config) {
  ScenarioSpec scenario;
  scenario.vehicle = plant.vehicle;
  scenario.gnc.attitude = plant.attitude;
  switch (plant.mixer) {
    case gnc::SaturationPriority::kClip:
      scenario.gnc.mixer.saturation_priority = "clip";
      break;
    case gnc::SaturationPriority::kThrust:
      scenario.gnc.mixer.saturation_priority = "thrust";
      break;
    case gnc::SaturationPriority::kAttitude:
      scenario.gnc.mixer.saturation_priority = "attitude";
      break;
  }
  scenario.gnc.height.thrust_gain_n = plant.thrust_gain_n;
  scenario.sensors.imu.rate_hz = plant.vehicle.integration_rate_hz;
  scenario.sensors.imu.latency_s = 0.0;
  world::WorldSpec& world = scenario.world;
  world.x_range_m = Eigen::Vector2d(-10.0, 10.0);
  world.y_range_m = Eigen::Vector2d(-10.0, 10.0);
  world.ceiling_m = config.hover_clearance_m + 20.0;
  world.octomap_resolution_m = 0.5;
  world.terrain.resolution_m = 1.0;
  scenario.mission.start_xy_m = Eigen::Vector2d::Zero();
  scenario.mission.heading_deg = 0.0;
  scenario.mission.speed_m_s = 0.0;
  scenario.mission.set_clearance_m = config.hover_clearance_m;
  scenario.divergence.max_motor_pinned_s = 0.0;
  return scenario;
}

bool Stable(const ProportionalExperiment& e) { return !e.diverged && e.cycle_amplitude_ratio < 1.0; }

double StartGain(double linear_gain, const NonlinearTuningConfig& config) {
  return linear_gain > 0.0 ? std::max(0.5 * linear_gain, config.lowest_gain) : config.lowest_gain;
}

}  // namespace

FieldErrors NonlinearTuningConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("hover_clearance_m", hover_clearance_m, &errors);
  RequireNonNegative("step_size", step_size, &errors);
  RequireInRange("thrust_step_fraction", thrust_step_fraction, 1e-6, 0.5, &errors);
  RequirePositive("periods", periods, &errors);
  RequirePositive("min_duration_s", min_duration_s, &errors);
  RequirePositive("max_duration_s", max_duration_s, &errors);
  if (max_duration_s < min_duration_s)
    errors.push_back({"max_duration_s", "expected >= min_duration_s, found " + FormatValue(max_duration_s)});
  RequirePositive("lowest_gain", lowest_gain, &errors);
  RequirePositive("highest_gain", highest_gain, &errors);
  if (highest_gain <= lowest_gain)
    errors.push_back({"highest_gain", "expected > lowest_gain, found " + FormatValue(highest_gain)});
  RequireInRange("gain_tolerance", gain_tolerance, 1e-9, 0.1, &errors);
  return errors;
}

gnc::VerticalPlantParameters NonlinearTuningPlant::Linearised() const {
  gnc::VerticalPlantParameters parameters;
  parameters.thrust_gain_n = thrust_gain_n;
  parameters.mass_kg = vehicle.mass_kg;
  parameters.motor_time_constant_s = vehicle.motor_time_constant_s;
  return parameters;
}

gnc::TransferFunction NonlinearTuningPlant::LinearTuningPlant() const {
  return gnc::TuningPlant(Linearised(), loop, cascade.inner, gnc::DerivativeForm::kOnMeasurement);
}

VehicleTuningRig::VehicleTuningRig(const NonlinearTuningPlant& plant, const NonlinearTuningConfig& config)
    : plant_(plant), config_(config), scenario_(RigScenario(plant, config)), world_(scenario_, FlightSeed{}) {}

ProportionalExperiment VehicleTuningRig::Fly(double gain) const {
  const NonlinearTuningPlant& plant = plant_;
  const NonlinearTuningConfig& config = config_;
  ProportionalExperiment experiment;
  experiment.gain = gain;
  const double linear_period = LinearOscillationPeriod(plant.LinearTuningPlant(), gain);
  experiment.duration_s = std::clamp(config.periods * linear_period, config.min_duration_s, config.max_duration_s);
  ScenarioSpec scenario = scenario_;
  scenario.mission.duration_s = experiment.duration_s;
  const double dt = scenario.vehicle.TimeStep();
  const auto steps = static_cast<long>(std::llround(experiment.duration_s / dt));

  const bool velocity_loop = plant.loop == gnc::TuningLoop::kInner;
  // The rig's hover thrust, trimmed for ground effect at the hover height (FlightModel).
  const double hover_thrust_n = scenario.vehicle.mass_kg * scenario.vehicle.gravity_m_s2 /
                                vehicle::GroundEffectFactor(scenario.vehicle, config.hover_clearance_m);
  // u(0+) per unit step: K (inner, single) or Kp1 K (outer, through the inner P).
  const double kick_per_step = plant.loop == gnc::TuningLoop::kOuter ? plant.cascade.inner.kp * gain : gain;
  experiment.step = config.step_size > 0.0
                        ? config.step_size
                        : config.thrust_step_fraction * hover_thrust_n / (plant.thrust_gain_n * kick_per_step);
  const double step = experiment.step;
  FlightRig rig;
  rig.setpoint = velocity_loop ? step : config.hover_clearance_m + step;
  rig.make_height_controller = [&plant,
                                gain](const gnc::ThrustLimits& limits) -> std::unique_ptr<gnc::HeightController> {
    switch (plant.loop) {
      case gnc::TuningLoop::kInner:
        return std::make_unique<VelocityProportionalLoop>(gain, limits);
      case gnc::TuningLoop::kOuter: {
        gnc::CascadeHeightConfig cascade = plant.cascade;
        cascade.outer = gnc::PidGains{gain, 0.0, 0.0};
        cascade.max_thrust_rate_n_s = 0.0;
        return std::make_unique<gnc::CascadeHeightController>(cascade, limits);
      }
      case gnc::TuningLoop::kSingle: {
        gnc::SingleLoopHeightConfig single;
        single.gains = gnc::PidGains{gain, 0.0, 0.0};
        return std::make_unique<gnc::SingleLoopHeightController>(single, limits);
      }
    }
    return nullptr;
  };
  Flight flight(scenario, FlightSeed{}, world_, rig);

  experiment.response.time_step_s = dt;
  experiment.response.final_value = 1.0;
  experiment.response.stable = true;
  experiment.response.output.reserve(static_cast<std::size_t>(steps) + 1);
  for (long k = 0; k <= steps; ++k) {
    const vehicle::VehicleState& state = flight.data().state;  // at t_k, before step k
    const double output = velocity_loop
                              ? state.velocity_m_s.z()
                              : state.position_m.z() - scenario.world.ground_height_m - config.hover_clearance_m;
    const double y = output / step;
    experiment.response.output.push_back(y);
    if (!std::isfinite(y) || std::abs(y) > 50.0 || state.position_m.z() - scenario.world.ground_height_m < 0.5) {
      experiment.diverged = true;
      break;
    }
    if (k == steps) break;
    const bool flying = flight.Step();
    experiment.motor_saturated =
        experiment.motor_saturated || flight.data().allocation_saturated || flight.data().height_command.saturated;
    if (!flying) {  // contact, left the rig's world or diverged before the experiment's end
      experiment.diverged = true;
      break;
    }
  }
  experiment.metrics = gnc::ComputeStepMetrics(experiment.response);
  MeasureCycles(experiment.response.output, dt, &experiment.cycle_amplitude_ratio, &experiment.cycle_period_s);
  if (experiment.diverged) {
    experiment.cycle_amplitude_ratio = kInfinity;
    experiment.metrics.decay_ratio = kInfinity;
  }
  return experiment;
}

ProportionalExperiment RunProportionalExperiment(const NonlinearTuningPlant& plant, const NonlinearTuningConfig& config,
                                                 double gain) {
  return VehicleTuningRig(plant, config).Fly(gain);
}

NonlinearAttenuationResult TuneByAttenuationOnVehicle(const NonlinearTuningPlant& plant,
                                                      const NonlinearTuningConfig& config, double target_decay_ratio) {
  NonlinearAttenuationResult result;
  const VehicleTuningRig rig(plant, config);
  result.linear = gnc::TuneByAttenuation(plant.LinearTuningPlant(), target_decay_ratio);
  gnc::AttenuationTuning& tuning = result.tuning;
  tuning.target_decay_ratio = target_decay_ratio;
  const auto fly = [&](double gain) {
    ++result.experiments;
    return rig.Fly(gain);
  };
  const auto reaches = [&](const ProportionalExperiment& e) {
    return !Stable(e) || e.metrics.decay_ratio >= target_decay_ratio;
  };
  double below = 0.0, above = 0.0;
  bool any_stable = false;
  ProportionalExperiment at_above;
  // A geometric scan up to a bound: how many gains it visits is not significant.
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter)
  for (double gain = StartGain(result.linear.found ? result.linear.proportional_gain : 0.0, config);
       gain <= config.highest_gain; gain *= kScanFactor) {
    ProportionalExperiment e = fly(gain);
    if (!Stable(e) && !any_stable) continue;
    any_stable = any_stable || Stable(e);
    if (reaches(e)) {
      above = gain;
      at_above = std::move(e);
      break;
    }
    below = gain;
  }
  if (!any_stable) {
    tuning.reason = "the P-only loop on the vehicle is unstable (growing oscillation) for every K tried in [" +
                    FormatValue(StartGain(0.0, config)) + ", " + FormatValue(config.highest_gain) +
                    "], so no decay ratio exists";
    return result;
  }
  if (above == 0.0) {
    tuning.reason = "the decay ratio of the P-only loop on the vehicle stays below " + FormatValue(target_decay_ratio) +
                    " for every K up to " + FormatValue(config.highest_gain);
    return result;
  }
  if (below == 0.0) {
    tuning.reason = "the decay ratio already exceeds " + FormatValue(target_decay_ratio) +
                    " at the first gain flown, K = " + FormatValue(above) + "; lower lowest_gain";
    return result;
  }
  if (!Stable(at_above)) {
    tuning.reason = "the P-only loop on the vehicle loses stability at K = " + FormatValue(above) +
                    " before its decay ratio reaches " + FormatValue(target_decay_ratio);
    return result;
  }
  while (above / below > 1.0 + config.gain_tolerance) {
    const double middle = std::sqrt(below * above);
    (reaches(fly(middle)) ? above : below) = middle;
  }
  const double ks = std::sqrt(below * above);
  const ProportionalExperiment e = fly(ks);
  result.motor_saturated = e.motor_saturated;
  tuning.proportional_gain = ks;
  tuning.decay_ratio = e.metrics.decay_ratio;
  if (!Stable(e) || std::abs(e.metrics.decay_ratio - target_decay_ratio) > 0.05 * target_decay_ratio) {
    const ProportionalExperiment low = fly(below), high = fly(above);
    tuning.reason = "the decay ratio of the P-only loop on the vehicle jumps from " +
                    FormatValue(low.metrics.decay_ratio) + " at K = " + FormatValue(below) + " to " +
                    FormatValue(high.metrics.decay_ratio) + " at K = " + FormatValue(above) +
                    " (a new excursion above the final value appears): no K gives " + FormatValue(target_decay_ratio) +
                    " within 5%";
    return result;
  }
  gnc::ApplyAttenuationRules(ks, e.metrics.decay_ratio, e.metrics.oscillation_period_s, e.metrics.first_peak_time_s,
                             &tuning);
  return result;
}

NonlinearZieglerNicholsResult TuneByZieglerNicholsOnVehicle(const NonlinearTuningPlant& plant,
                                                            const NonlinearTuningConfig& config) {
  NonlinearZieglerNicholsResult result;
  const VehicleTuningRig rig(plant, config);
  result.linear = gnc::TuneByZieglerNichols(plant.LinearTuningPlant());
  gnc::ZieglerNicholsTuning& tuning = result.tuning;
  const auto fly = [&](double gain) {
    ++result.experiments;
    return rig.Fly(gain);
  };
  double stable_gain = 0.0, unstable_gain = 0.0;
  const double start = StartGain(result.linear.found ? result.linear.ultimate_gain : 0.0, config);
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): a geometric scan up to a bound, as above
  for (double gain = start; gain <= config.highest_gain; gain *= kScanFactor) {
    if (Stable(fly(gain))) {
      stable_gain = gain;
    } else if (stable_gain > 0.0) {
      unstable_gain = gain;
      break;
    }
  }
  if (stable_gain == 0.0) {
    tuning.reason = "the P-only loop on the vehicle oscillates with growing amplitude for every K tried in [" +
                    FormatValue(start) + ", " + FormatValue(config.highest_gain) + "]: no ultimate gain";
    return result;
  }
  if (unstable_gain == 0.0) {
    tuning.reason = "the P-only loop on the vehicle stays stable for every K up to " +
                    FormatValue(config.highest_gain) + ": no ultimate gain found";
    return result;
  }
  while (unstable_gain / stable_gain > 1.0 + config.gain_tolerance) {
    const double middle = std::sqrt(stable_gain * unstable_gain);
    (Stable(fly(middle)) ? stable_gain : unstable_gain) = middle;
  }
  const ProportionalExperiment just_below = fly(stable_gain);
  result.cycle_amplitude_ratio = just_below.cycle_amplitude_ratio;
  result.motor_saturated = just_below.motor_saturated;
  const double ku = std::sqrt(stable_gain * unstable_gain);
  if (just_below.cycle_period_s <= 0.0) {
    tuning.reason =
        "the loop on the vehicle loses stability at K = " + FormatValue(ku) + " without an oscillation: no period";
    return result;
  }
  if (just_below.motor_saturated) {
    tuning.reason = "the loop on the vehicle oscillates without decay only from K = " + FormatValue(ku) +
                    ", with the rotors at their speed limits (a limit cycle of the thrust envelope, not an "
                    "ultimate gain of the loop); use a smaller step";
    tuning.ultimate_gain = ku;
    tuning.ultimate_period_s = just_below.cycle_period_s;
    return result;
  }
  gnc::ApplyZieglerNicholsRules(ku, just_below.cycle_period_s, &tuning);
  return result;
}

}  // namespace ridgeline::sim
