#include "gnc/height_loop_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "gnc/pid_controller.h"

namespace ridgeline::gnc {
namespace {

const PidGains kPaperSingle{0.009267, 12.5, 2.7398};
const PidGains kPaperInner{0.037975, 0.117, 0.039};
const PidGains kPaperOuter{3.8235, 5.1282, 0.04875};

TEST(HeightLoopAnalysisTest, PaperPlantIsTheirTransferFunction) {
  const TransferFunction gh = VerticalPlantParameters{}.HeightPlant();
  // 8398.7 / (s^2 (s + 6.5)), paper eq. 29.
  EXPECT_NEAR(gh.numerator[0], 8398.7, 0.1);
  ASSERT_EQ(gh.denominator.size(), 4u);
  EXPECT_NEAR(gh.denominator[2], 6.536, 1e-3);
}

TEST(HeightLoopAnalysisTest, SingleLoopCharacteristicPolynomialIsHandComputed) {
  // s^4 + a s^3 + b Kp Td s^2 + b Kp s + b Kp / Ti with b = 8398.7, a = 1/0.153.
  const TransferFunction closed =
      SingleLoopClosedLoop(VerticalPlantParameters{}, kPaperSingle, DerivativeForm::kOnMeasurement);
  const double b = 1542.0 / (1.2 * 0.153), kp = kPaperSingle.kp;
  const Polynomial& d = closed.denominator;
  ASSERT_EQ(d.size(), 5u);
  const double lead = d[4];
  EXPECT_NEAR(d[3] / lead, 1.0 / 0.153, 1e-9);
  EXPECT_NEAR(d[2] / lead, b * kp * kPaperSingle.td_s, 1e-9);
  EXPECT_NEAR(d[1] / lead, b * kp, 1e-9);
  EXPECT_NEAR(d[0] / lead, b * kp / kPaperSingle.ti_s, 1e-9);
  // With the derivative on the measurement the only zero is the PI's, -1/Ti.
  ASSERT_EQ(closed.Zeros().size(), 1u);
  EXPECT_NEAR(closed.Zeros()[0].real(), -1.0 / kPaperSingle.ti_s, 1e-12);
  // With the derivative on the error the zeros are the roots of Td s^2 + s + 1/Ti.
  const auto zeros = SingleLoopClosedLoop(VerticalPlantParameters{}, kPaperSingle, DerivativeForm::kOnError).Zeros();
  ASSERT_EQ(zeros.size(), 2u);
  const double td = kPaperSingle.td_s, ti = kPaperSingle.ti_s;
  const double disc = std::sqrt(1.0 - 4.0 * td / ti);
  EXPECT_NEAR(zeros[0].real(), (-1.0 + disc) / (2.0 * td), 1e-9);
  EXPECT_NEAR(zeros[1].real(), (-1.0 - disc) / (2.0 * td), 1e-9);
}

/// Plant states of G_h: acceleration a' = (b u - a)/Tm... integrated by RK4.
struct PlantState {
  double height = 0.0, velocity = 0.0, acceleration = 0.0;
};

void StepPlant(double u, double dt, PlantState* state) {
  const double tm = 0.153, k_over_m = 1542.0 / 1.2;
  auto f = [&](const PlantState& s) {
    return PlantState{s.velocity, s.acceleration, (k_over_m * u - s.acceleration) / tm};
  };
  auto add = [](const PlantState& s, const PlantState& d, double h) {
    return PlantState{s.height + h * d.height, s.velocity + h * d.velocity, s.acceleration + h * d.acceleration};
  };
  const PlantState k1 = f(*state), k2 = f(add(*state, k1, dt / 2)), k3 = f(add(*state, k2, dt / 2)),
                   k4 = f(add(*state, k3, dt));
  state->height += dt / 6 * (k1.height + 2 * k2.height + 2 * k3.height + k4.height);
  state->velocity += dt / 6 * (k1.velocity + 2 * k2.velocity + 2 * k3.velocity + k4.velocity);
  state->acceleration += dt / 6 * (k1.acceleration + 2 * k2.acceleration + 2 * k3.acceleration + k4.acceleration);
}

TEST(HeightLoopAnalysisTest, GivenFlightPidControllersWhenSteppedOnPlantThenTheyFollowTheLinearClosedLoop) {
  // The discrete controllers the flight code runs (derivative on the measured
  // rate) against the exact closed-loop step responses of the analysis.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double dt = 1e-4;
  const VerticalPlantParameters plant;
  {
    const StepResponse exact =
        ComputeStepResponse(SingleLoopClosedLoop(plant, kPaperSingle, DerivativeForm::kOnMeasurement), 30.0, dt);
    PidController pid(kPaperSingle, -kInf, kInf);
    PlantState state;
    double worst = 0.0;
    for (std::size_t k = 1; k < exact.output.size(); ++k) {
      const double u = pid.Update(1.0 - state.height, state.velocity, dt);
      StepPlant(u, dt, &state);
      worst = std::max(worst, std::abs(state.height - exact.output[k]));
    }
    EXPECT_LT(worst, 2e-3);
  }
  {
    const StepResponse exact = ComputeStepResponse(
        CascadeClosedLoop(plant, kPaperInner, kPaperOuter, DerivativeForm::kOnMeasurement), 10.0, dt);
    PidController outer(kPaperOuter, -kInf, kInf), inner(kPaperInner, -kInf, kInf);
    PlantState state;
    double worst = 0.0;
    for (std::size_t k = 1; k < exact.output.size(); ++k) {
      const double w_set = outer.Update(1.0 - state.height, state.velocity, dt);
      const double u = inner.Update(w_set - state.velocity, state.acceleration, dt);
      StepPlant(u, dt, &state);
      worst = std::max(worst, std::abs(state.height - exact.output[k]));
    }
    EXPECT_LT(worst, 5e-3);
  }
}

TEST(HeightLoopAnalysisTest, GivenInnerLoopWhenAttenuationTunedThenDecayIsFourToOneWithinFivePercent) {
  const TransferFunction gv = VerticalPlantParameters{}.VelocityPlant();
  const AttenuationTuning tuning = TuneByAttenuation(gv, 0.25);
  ASSERT_TRUE(tuning.found) << tuning.reason;
  EXPECT_NEAR(tuning.decay_ratio, 0.25, 0.05 * 0.25);
  // Independent check: the P-only loop s^2 + a s + K b is second order, so a
  // decay ratio of 1/4 means zeta = ln 4 / sqrt(4 pi^2 + ln^2 4) and K b = (a / (2 zeta))^2.
  const double a = 1.0 / 0.153, b = 1542.0 / (1.2 * 0.153);
  const double zeta =
      std::log(4.0) / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + std::log(4.0) * std::log(4.0));
  const double ks = std::pow(a / (2.0 * zeta), 2) / b;
  EXPECT_NEAR(tuning.proportional_gain, ks, 1e-3 * ks);
  const double wd = (a / (2.0 * zeta)) * std::sqrt(1.0 - zeta * zeta);
  EXPECT_NEAR(tuning.period_s, 2.0 * std::numbers::pi / wd, 2e-3);
  // Table 2 PID row.
  EXPECT_DOUBLE_EQ(tuning.pid.kp, tuning.proportional_gain / 0.8);
  EXPECT_DOUBLE_EQ(tuning.pid.ti_s, 0.3 * tuning.period_s);
  EXPECT_DOUBLE_EQ(tuning.pid.td_s, 0.1 * tuning.period_s);
  // And the resulting P loop, re-simulated, decays 4:1.
  const StepResponseMetrics m = ComputeStepMetrics(ComputeStepResponse(
      CloseLoop(gv, TransferFunction{{tuning.proportional_gain}, {1.0}}, TransferFunction{{0.0}, {1.0}})));
  EXPECT_NEAR(m.decay_ratio, 0.25, 0.05 * 0.25);
}

TEST(HeightLoopAnalysisTest, GivenOuterLoopAroundPublishedInnerWhenAttenuationThenNoFourToOneExists) {
  // Around the published inner loop the P-only outer response is a slow rise
  // with the inner loop's ~15 rad/s ripple on it: below K ~ 2.4 nothing
  // overshoots, above it the ripple's excursions grow (decay ratio > 1).
  const TransferFunction outer_plant =
      TuningPlant(VerticalPlantParameters{}, TuningLoop::kOuter, kPaperInner, DerivativeForm::kOnMeasurement);
  const AttenuationTuning tuning = TuneByAttenuation(outer_plant, 0.25);
  EXPECT_FALSE(tuning.found);
  EXPECT_NE(tuning.reason.find("jumps"), std::string::npos) << tuning.reason;
  // The paper's outer Kp2 = 3.8235 implies K_s = 0.8 Kp2 = 3.06 (Table 2's
  // PID row): its P-only loop does not decay 4:1 either.
  const StepResponseMetrics m = ComputeStepMetrics(ComputeStepResponse(
      CloseLoop(outer_plant, TransferFunction{{0.8 * kPaperOuter.kp}, {1.0}}, TransferFunction{{0.0}, {1.0}}), 20.0));
  EXPECT_GT(std::abs(m.decay_ratio - 0.25), 0.05 * 0.25) << m.decay_ratio;
}

TEST(HeightLoopAnalysisTest, GivenHeightPlantWhenPOnlyThenNoDecayRatioAndNoUltimateGain) {
  // s^3 + a s^2 + K b lacks the s term: unstable for every K (Routh).
  const TransferFunction gh = VerticalPlantParameters{}.HeightPlant();
  EXPECT_FALSE(TuneByAttenuation(gh).found);
  EXPECT_FALSE(TuneByZieglerNichols(gh).found);
  // G_v's P loop is stable for every K: no ultimate gain either.
  EXPECT_FALSE(TuneByZieglerNichols(VerticalPlantParameters{}.VelocityPlant()).found);
}

TEST(HeightLoopAnalysisTest, GivenThirdOrderLagWhenZieglerNicholsThenUltimateGainIsRouthValue) {
  // 1 / (s + 1)^3: K_u = 8, omega_u = sqrt(3).
  const TransferFunction plant{{1.0}, {1.0, 3.0, 3.0, 1.0}};
  const ZieglerNicholsTuning tuning = TuneByZieglerNichols(plant);
  ASSERT_TRUE(tuning.found) << tuning.reason;
  EXPECT_NEAR(tuning.ultimate_gain, 8.0, 1e-6);
  EXPECT_NEAR(tuning.ultimate_period_s, 2.0 * std::numbers::pi / std::sqrt(3.0), 1e-6);
  EXPECT_DOUBLE_EQ(tuning.pid.kp, 0.6 * tuning.ultimate_gain);
}

}  // namespace
}  // namespace ridgeline::gnc
