#include "gnc/hover_thrust_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace ridgeline::gnc {
namespace {

constexpr double kGravity = 9.81;
constexpr double kNominalN = 14.7;  // m g of a 1.5 kg vehicle

// The vertical acceleration a thrust T at tilt makes on a vehicle whose true hover thrust is T_h.
double TrueAcceleration(double thrust_n, double cos_tilt, double true_hover_n) {
  return kGravity * (thrust_n * cos_tilt / true_hover_n - 1.0);
}

HoverThrustEstimatorConfig WithoutLag() {
  HoverThrustEstimatorConfig config;
  config.thrust_time_constant_s = 0.0;
  return config;
}

bool HasPath(const FieldErrors& errors, const std::string& path) {
  for (const FieldError& error : errors) {
    if (error.path == path) return true;
  }
  return false;
}

// Catches a sign error in H (the estimate runs away) or a wrong measurement model: a 7 % heavier
// vehicle climbing under a constant thrust (constant acceleration) is learnt to 0.1 %.
TEST(HoverThrustEstimatorTest, GivenConstantAccelerationWhenTrueHoverThrustDiffersThenConverges) {
  const double true_hover = 1.07 * kNominalN;
  for (const double thrust : {1.1 * true_hover, true_hover, 0.95 * true_hover}) {
    HoverThrustEstimator estimator(WithoutLag(), kNominalN, kGravity);
    const double acceleration = TrueAcceleration(thrust, 1.0, true_hover);
    for (int k = 0; k < 5000; ++k) estimator.Update(thrust, 1.0, acceleration, 0.004);  // 20 s at 250 Hz
    EXPECT_NEAR(estimator.hover_thrust_n(), true_hover, 1e-3 * true_hover) << thrust;
    EXPECT_EQ(estimator.rejected_count(), 0);
  }
}

// Catches the tilt ignored (T instead of T cos(tilt) balancing gravity): tilted 25 degrees in steady
// level flight the estimate stays at the true T_h, not T.
TEST(HoverThrustEstimatorTest, GivenTiltedLevelFlightThenEstimateIsVerticalThrustNotTotal) {
  const double true_hover = 0.96 * kNominalN;
  const double cos_tilt = std::cos(25.0 * std::numbers::pi / 180.0);
  const double thrust = true_hover / cos_tilt;
  HoverThrustEstimator estimator(WithoutLag(), kNominalN, kGravity);
  for (int k = 0; k < 5000; ++k) estimator.Update(thrust, cos_tilt, 0.0, 0.004);
  EXPECT_NEAR(estimator.hover_thrust_n(), true_hover, 1e-3 * true_hover);
}

// Catches a wrong gain or H: the first update is the documented scalar Kalman step computed by hand,
// P = P0 + (q_h T0)^2 dt, H = -g T / T0^2, K = P H / (H P H + R), T_h = T0 + K (a - g (T / T0 - 1)).
TEST(HoverThrustEstimatorTest, GivenOneMeasurementThenKalmanStepByHand) {
  const HoverThrustEstimatorConfig config = WithoutLag();
  HoverThrustEstimator estimator(config, kNominalN, kGravity);
  const double thrust = 15.5, acceleration = 0.3, dt = 0.01;
  estimator.Update(thrust, 1.0, acceleration, dt);
  const double p = std::pow(config.initial_std_fraction * kNominalN, 2) +
                   std::pow(config.process_noise_per_sqrt_s * kNominalN, 2) * dt;
  const double h = -kGravity * thrust / (kNominalN * kNominalN);
  const double s = h * p * h + config.acceleration_noise_m_s2 * config.acceleration_noise_m_s2;
  const double gain = p * h / s;
  const double innovation = acceleration - kGravity * (thrust / kNominalN - 1.0);
  EXPECT_NEAR(estimator.hover_thrust_n(), kNominalN + gain * innovation, 1e-12);
  EXPECT_NEAR(estimator.variance(), p * (1.0 - gain * h), 1e-12);
}

// Catches a wrong motor time constant (or dt / Tm inverted): after a command step the modelled
// thrust is the first-order step response, 1 - e^-1 of the step at t = Tm and 1 - e^-3 at 3 Tm.
TEST(HoverThrustEstimatorTest, GivenThrustCommandStepThenModelledThrustIsFirstOrderWithMotorTimeConstant) {
  HoverThrustEstimatorConfig config;
  config.thrust_time_constant_s = 0.153;
  HoverThrustEstimator estimator(config, kNominalN, kGravity);
  const double step = 3.0, command = kNominalN + step;
  const int steps_per_tau = 153;
  const double dt = config.thrust_time_constant_s / steps_per_tau;
  double t = 0.0;
  for (const int taus : {1, 3}) {
    while (t < taus * config.thrust_time_constant_s - 0.5 * dt) {
      estimator.Update(command, 1.0, 0.0, dt);
      t += dt;
    }
    EXPECT_NEAR(estimator.modelled_thrust_n(), kNominalN + step * (1.0 - std::exp(-static_cast<double>(taus))), 1e-9)
        << taus << " tau";
  }
  HoverThrustEstimator instant(WithoutLag(), kNominalN, kGravity);
  instant.Update(command, 1.0, 0.0, dt);
  EXPECT_EQ(instant.modelled_thrust_n(), command);
}

// Catches the lag left out of the measurement model: a vehicle whose motors lag by Tm, flown through
// thrust steps at its true hover thrust, must not move the estimate (with Tm = 0 it moves by percents).
TEST(HoverThrustEstimatorTest, GivenLaggedMotorsWhenThrustStepsThenNoFalseHoverThrustChange) {
  const double tm = 0.153, dt = 0.001;
  auto worst_relative_error = [&](double model_time_constant_s) {
    HoverThrustEstimatorConfig config;
    config.thrust_time_constant_s = model_time_constant_s;
    HoverThrustEstimator estimator(config, kNominalN, kGravity);
    double motor_thrust = kNominalN, worst = 0.0;
    for (int k = 0; k < 4000; ++k) {
      const double command = kNominalN * (((k / 500) % 2 == 0) ? 1.15 : 0.9);
      motor_thrust = command + (motor_thrust - command) * std::exp(-dt / tm);
      estimator.Update(command, 1.0, TrueAcceleration(motor_thrust, 1.0, kNominalN), dt);
      worst = std::fmax(worst, std::abs(estimator.hover_thrust_n() / kNominalN - 1.0));
    }
    return worst;
  };
  EXPECT_LT(worst_relative_error(tm), 1e-9);
  EXPECT_GT(worst_relative_error(0.0), 0.02);
}

// Catches a missing or inverted innovation gate: a 40 m/s^2 spike is not fused, and counted.
TEST(HoverThrustEstimatorTest, GivenOutlierAccelerationThenRejectedAndEstimateUnchanged) {
  const HoverThrustEstimatorConfig config = WithoutLag();
  HoverThrustEstimator estimator(config, kNominalN, kGravity);
  const double dt = 0.004;
  estimator.Update(kNominalN, 1.0, 40.0, dt);
  EXPECT_EQ(estimator.rejected_count(), 1);
  EXPECT_EQ(estimator.hover_thrust_n(), kNominalN);
  // Only the random walk's growth, no measurement update.
  EXPECT_NEAR(estimator.variance(),
              std::pow(config.initial_std_fraction * kNominalN, 2) +
                  std::pow(config.process_noise_per_sqrt_s * kNominalN, 2) * dt,
              1e-12);
  estimator.Update(kNominalN, 1.0, 0.0, dt);  // a consistent sample is fused again
  EXPECT_EQ(estimator.rejected_count(), 1);
}

// Catches a gate on the wrong quantity (e.g. sigma not squared, or S without the square root):
// an innovation 1 % inside gate sqrt(S) is fused, 1 % outside is not, S = H P H + R by hand.
TEST(HoverThrustEstimatorTest, GivenInnovationAtTheGateThenFusedInsideAndRejectedOutside) {
  const HoverThrustEstimatorConfig config = WithoutLag();
  const double dt = 0.004;
  const double p = std::pow(config.initial_std_fraction * kNominalN, 2) +
                   std::pow(config.process_noise_per_sqrt_s * kNominalN, 2) * dt;
  const double h = -kGravity / kNominalN;  // at T = T_h = T0 the predicted acceleration is 0
  const double gate = config.innovation_gate_sigma *
                      std::sqrt(h * p * h + config.acceleration_noise_m_s2 * config.acceleration_noise_m_s2);
  for (const double sign : {1.0, -1.0}) {
    HoverThrustEstimator inside(config, kNominalN, kGravity);
    inside.Update(kNominalN, 1.0, sign * 0.99 * gate, dt);
    EXPECT_EQ(inside.rejected_count(), 0) << sign;
    EXPECT_NE(inside.hover_thrust_n(), kNominalN) << sign;
    HoverThrustEstimator outside(config, kNominalN, kGravity);
    outside.Update(kNominalN, 1.0, sign * 1.01 * gate, dt);
    EXPECT_EQ(outside.rejected_count(), 1) << sign;
    EXPECT_EQ(outside.hover_thrust_n(), kNominalN) << sign;
  }
}

// Catches a NaN measurement passing the gate (NaN compares false): it pinned the estimate at the
// 0.5x bound, from where the gate rejected every later, valid sample.
TEST(HoverThrustEstimatorTest, GivenNonFiniteMeasurementThenRejectedAndEstimateKept) {
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    HoverThrustEstimator estimator(WithoutLag(), kNominalN, kGravity);
    const double true_hover = 1.05 * kNominalN;
    for (int k = 0; k < 2500; ++k)
      estimator.Update(kNominalN, 1.0, TrueAcceleration(kNominalN, 1.0, true_hover), 0.004);
    const double learnt = estimator.hover_thrust_n();
    estimator.Update(kNominalN, 1.0, bad, 0.004);
    EXPECT_EQ(estimator.rejected_count(), 1) << bad;
    EXPECT_EQ(estimator.hover_thrust_n(), learnt) << bad;
    EXPECT_TRUE(std::isfinite(estimator.variance())) << bad;
    for (int k = 0; k < 2500; ++k)
      estimator.Update(kNominalN, 1.0, TrueAcceleration(kNominalN, 1.0, true_hover), 0.004);
    EXPECT_NEAR(estimator.hover_thrust_n(), true_hover, 1e-3 * true_hover) << bad;
  }
}

// Catches a missing bound: a true hover thrust 3x (or 0.3x) nominal leaves the estimate at 2x (0.5x).
TEST(HoverThrustEstimatorTest, GivenTrueHoverThrustFarFromNominalThenEstimateBoundedToFactorTwo) {
  HoverThrustEstimatorConfig config = WithoutLag();
  config.acceleration_noise_m_s2 = 10.0;  // wide enough that the gate passes the large innovations
  for (const double factor : {3.0, 0.3}) {
    HoverThrustEstimator estimator(config, kNominalN, kGravity);
    const double true_hover = factor * kNominalN;
    for (int k = 0; k < 20000; ++k) {
      estimator.Update(kNominalN, 1.0, TrueAcceleration(kNominalN, 1.0, true_hover), 0.004);
      ASSERT_LE(estimator.hover_thrust_n(), 2.0 * kNominalN);
      ASSERT_GE(estimator.hover_thrust_n(), 0.5 * kNominalN);
    }
    EXPECT_EQ(estimator.hover_thrust_n(), (factor > 1.0 ? 2.0 : 0.5) * kNominalN) << factor;
  }
}

// Catches Validate() letting through zero noise, a zero gate, a zero initial spread or a negative lag.
TEST(HoverThrustEstimatorTest, GivenInvalidConfigWhenValidateThenEachFieldNamed) {
  EXPECT_TRUE(HoverThrustEstimatorConfig{}.Validate().empty());
  EXPECT_TRUE(WithoutLag().Validate().empty());
  HoverThrustEstimatorConfig config;
  config.process_noise_per_sqrt_s = -0.001;
  config.acceleration_noise_m_s2 = 0.0;
  config.innovation_gate_sigma = 0.0;
  config.initial_std_fraction = 0.0;
  config.thrust_time_constant_s = -0.1;
  const FieldErrors errors = config.Validate();
  EXPECT_EQ(errors.size(), 5U);
  for (const char* path : {"process_noise_per_sqrt_s", "acceleration_noise_m_s2", "innovation_gate_sigma",
                           "initial_std_fraction", "thrust_time_constant_s"}) {
    EXPECT_TRUE(HasPath(errors, path)) << path;
  }
}

}  // namespace
}  // namespace ridgeline::gnc
