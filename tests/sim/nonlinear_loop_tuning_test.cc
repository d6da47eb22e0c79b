// The attenuation-curve and Ziegler-Nichols experiments on the nonlinear
// vehicle, against the linear model of the same vehicle (the paper's G_v,
// G_h with the vehicle's m, Tm and K, linearised at hover).
//
// The experiments step by a setpoint sized so that the first thrust kick is
// 2% of the hover thrust, where thrust = cT Omega^2 is within 1% of its
// linearisation, from a trimmed hover at 5 m. What then remains between the
// vehicle and the paper's continuous G(s) is the 1 kHz control loop: the
// command is computed from the state at t_k and held for 1 ms, an effective
// delay of T/2 = 0.5 ms. So:
//  - against the linear model with that delay (first-order Pade
//    (1 - s T/4) / (1 + s T/4), exact to 0.01 degrees at 15 rad/s, or the
//    hand values below) gains and periods must agree within 1%;
//  - against the paper's undelayed model the 4:1 gain of the velocity loop
//    is 3.4% lower (hand value: with e^{-s tau} the characteristic
//    s^2 + a s + K b becomes s^2 + (a - K b tau) s + K b, and zeta = 0.2154
//    (4:1) is reached at sqrt(K b) = (sqrt(zeta^2 + tau a) - zeta) / tau =
//    14.91 rad/s, K = 0.02470, against a / (2 zeta) = 15.17 rad/s,
//    K = 0.02557 without delay), so 5% is the stated tolerance there.

#include "sim/nonlinear_loop_tuning.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ridgeline::campaigns {
namespace {

constexpr double kWithDelay = 0.01;     // relative, against the linear model with the 0.5 ms delay
constexpr double kWithoutDelay = 0.05;  // relative, against the paper's undelayed G(s)

/// `plant` times the first-order Pade approximation of e^{-s T/2}, T the physics/control step.
gnc::TransferFunction WithHalfStepDelay(const gnc::TransferFunction& plant, double step_s) {
  const double tau = step_s / 2.0;
  gnc::TransferFunction delayed = plant;
  delayed.numerator = gnc::Multiply(plant.numerator, {1.0, -tau / 2.0});
  delayed.denominator = gnc::Multiply(plant.denominator, {1.0, tau / 2.0});
  return delayed;
}

sim::NonlinearTuningPlant TableOneVehicle(gnc::TuningLoop loop) {
  sim::NonlinearTuningPlant plant;  // Table 1 vehicle, paper's K, paper's cascade gains
  plant.loop = loop;
  return plant;
}

TEST(NonlinearLoopTuningTest, LinearisedPlantIsThePapersTransferFunctionWithTheVehicleMass) {
  // Given the Table 1 vehicle (m = 1.12 kg, Tm = 0.153 s) and K = 1542 N,
  const sim::NonlinearTuningPlant plant = TableOneVehicle(gnc::TuningLoop::kInner);
  // then G_v = (K / (m Tm)) / (s (s + 1/Tm)): 1542 / (1.12 * 0.153) = 8998.6.
  const gnc::TransferFunction gv = plant.LinearTuningPlant();
  EXPECT_NEAR(gv.numerator[0], 1542.0 / (1.12 * 0.153), 1e-9);
  EXPECT_NEAR(gv.denominator[1], 1.0 / 0.153, 1e-12);
}

TEST(NonlinearLoopTuningTest, SmallStepOfTheVehicleFollowsItsLinearisation) {
  // Given the P-only velocity loop at K = 0.027 on the vehicle, hovering at 5 m,
  const sim::NonlinearTuningPlant plant = TableOneVehicle(gnc::TuningLoop::kInner);
  const sim::NonlinearTuningConfig config;
  const sim::ProportionalExperiment flown = sim::RunProportionalExperiment(plant, config, 0.027);
  // when the same loop is closed on the linear model (exact ZOH response at 1 ms),
  const gnc::TransferFunction closed = gnc::CloseLoop(plant.LinearTuningPlant(), gnc::TransferFunction{{0.027}, {1.0}},
                                                      gnc::TransferFunction{{0.0}, {1.0}});
  const gnc::StepResponse linear = gnc::ComputeStepResponse(closed, flown.duration_s, 1e-3);
  // then the unit-step responses agree sample by sample within 3% of the step.
  ASSERT_FALSE(flown.diverged);
  ASSERT_GE(linear.output.size(), 2000u);
  double worst = 0.0;
  const std::size_t n = std::min(linear.output.size(), flown.response.output.size());
  for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(flown.response.output[k] - linear.output[k]));
  EXPECT_LT(worst, 0.03);
  EXPECT_FALSE(flown.motor_saturated);
}

TEST(NonlinearLoopTuningTest, InnerLoopAttenuationGainDecaysFourToOneWhenReflown) {
  // Given the attenuation method run on the vehicle's velocity loop,
  const sim::NonlinearTuningPlant plant = TableOneVehicle(gnc::TuningLoop::kInner);
  sim::NonlinearTuningConfig config;
  config.gain_tolerance = 1e-3;
  const sim::NonlinearAttenuationResult result = sim::TuneByAttenuationOnVehicle(plant, config, 0.25);
  ASSERT_TRUE(result.tuning.found) << result.tuning.reason;
  ASSERT_TRUE(result.linear.found) << result.linear.reason;
  // when the found K_s is flown again (a fresh experiment),
  const sim::ProportionalExperiment again =
      sim::RunProportionalExperiment(plant, config, result.tuning.proportional_gain);
  // then successive peaks decay 4:1 within 5%,
  EXPECT_NEAR(again.metrics.decay_ratio, 0.25, 0.05 * 0.25);
  // and K_s and T_s agree with the linear model of the same vehicle: within
  // 1% of the hand values with the 1 kHz loop's half-step delay (K 0.02470;
  // T_s = 2 pi / (14.91 sqrt(1 - 0.2154^2)) = 0.4315 s), within 5% of the
  // undelayed model's (3.4% by hand),
  EXPECT_NEAR(result.tuning.proportional_gain / 0.02470, 1.0, kWithDelay);
  EXPECT_NEAR(result.tuning.period_s / 0.4315, 1.0, kWithDelay);
  EXPECT_NEAR(result.tuning.proportional_gain / result.linear.proportional_gain, 1.0, kWithoutDelay);
  EXPECT_NEAR(result.tuning.period_s / result.linear.period_s, 1.0, kWithoutDelay);
  EXPECT_FALSE(result.motor_saturated);
  // Table 2's PID: Kp = K_s / 0.8, Ti = 0.3 T_s, Td = 0.1 T_s.
  EXPECT_DOUBLE_EQ(result.tuning.pid.kp, result.tuning.proportional_gain / 0.8);
  EXPECT_DOUBLE_EQ(result.tuning.pid.ti_s, 0.3 * result.tuning.period_s);
  EXPECT_DOUBLE_EQ(result.tuning.pid.td_s, 0.1 * result.tuning.period_s);
}

TEST(NonlinearLoopTuningTest, OuterLoopUltimateGainMatchesTheLinearModel) {
  // Given Ziegler-Nichols on the vehicle's height loop around the paper's inner PID,
  const sim::NonlinearTuningPlant plant = TableOneVehicle(gnc::TuningLoop::kOuter);
  sim::NonlinearTuningConfig config;
  config.gain_tolerance = 1e-3;
  const sim::NonlinearZieglerNicholsResult result = sim::TuneByZieglerNicholsOnVehicle(plant, config);
  // then K_u and T_u agree with the linear model's analytic ones (poles on the
  // imaginary axis): within 1% with the half-step delay, 5% without.
  ASSERT_TRUE(result.linear.found) << result.linear.reason;
  ASSERT_TRUE(result.tuning.found) << result.tuning.reason;
  const gnc::ZieglerNicholsTuning delayed =
      gnc::TuneByZieglerNichols(WithHalfStepDelay(plant.LinearTuningPlant(), plant.vehicle.TimeStep()));
  ASSERT_TRUE(delayed.found) << delayed.reason;
  EXPECT_NEAR(result.tuning.ultimate_gain / delayed.ultimate_gain, 1.0, kWithDelay);
  EXPECT_NEAR(result.tuning.ultimate_period_s / delayed.ultimate_period_s, 1.0, kWithDelay);
  EXPECT_NEAR(result.tuning.ultimate_gain / result.linear.ultimate_gain, 1.0, kWithoutDelay);
  EXPECT_NEAR(result.tuning.ultimate_period_s / result.linear.ultimate_period_s, 1.0, kWithoutDelay);
  EXPECT_FALSE(result.motor_saturated);
  // Just below K_u the oscillation barely decays.
  EXPECT_GT(result.cycle_amplitude_ratio, 0.9);
  EXPECT_LT(result.cycle_amplitude_ratio, 1.0);
}

TEST(NonlinearLoopTuningTest, SampledVelocityLoopHasTheUltimateGainItsHalfStepDelayGives) {
  // Given Ziegler-Nichols on the vehicle's P-only velocity loop (the paper's
  // continuous G_v is stable for every K: its phase never reaches -180 degrees),
  const sim::NonlinearTuningPlant plant = TableOneVehicle(gnc::TuningLoop::kInner);
  sim::NonlinearTuningConfig config;
  config.gain_tolerance = 1e-3;
  const sim::NonlinearZieglerNicholsResult result = sim::TuneByZieglerNicholsOnVehicle(plant, config);
  ASSERT_FALSE(result.linear.found);
  // then the 1 kHz loop does oscillate, where -90 - atan(w Tm) - w T/2 = -180
  // degrees (w about sqrt(2 / (Tm T)) = 114 rad/s): the delayed linear model's K_u, T_u within 1%.
  ASSERT_TRUE(result.tuning.found) << result.tuning.reason;
  const gnc::ZieglerNicholsTuning delayed =
      gnc::TuneByZieglerNichols(WithHalfStepDelay(plant.LinearTuningPlant(), plant.vehicle.TimeStep()));
  ASSERT_TRUE(delayed.found) << delayed.reason;
  EXPECT_NEAR(result.tuning.ultimate_gain / delayed.ultimate_gain, 1.0, kWithDelay);
  EXPECT_NEAR(result.tuning.ultimate_period_s / delayed.ultimate_period_s, 1.0, kWithDelay);
}

TEST(NonlinearLoopTuningTest, SingleLoopProportionalHeightControlGrowsOnTheVehicle) {
  // Given P-only height control on the vehicle (G_h's s^3 + a s^2 + K b lacks
  // the s term: unstable for every K by Routh),
  const sim::NonlinearTuningPlant plant = TableOneVehicle(gnc::TuningLoop::kSingle);
  const sim::NonlinearTuningConfig config;
  // when a 0.1 m step is flown at K = 0.005,
  const sim::ProportionalExperiment flown = sim::RunProportionalExperiment(plant, config, 0.005);
  // then the oscillation grows from cycle to cycle.
  EXPECT_GT(flown.cycle_amplitude_ratio, 1.0);
}

TEST(NonlinearLoopTuningTest, ConfigRejectsAnInvertedDurationRange) {
  sim::NonlinearTuningConfig config;
  config.min_duration_s = 10.0;
  config.max_duration_s = 5.0;
  const FieldErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "max_duration_s");
}

}  // namespace
}  // namespace ridgeline::campaigns
