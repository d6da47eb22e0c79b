#include "gnc/pid_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ridgeline::gnc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(PidControllerTest, GivenPiWithZeroOnPlantPoleWhenStepThenFirstOrderClosedLoop) {
  // Plant T y' = -y + u. With Ti = T the PI zero cancels the plant pole and
  // the closed loop is y(t) = 1 - exp(-Kp t / T).
  const double plant_time_constant = 0.5, kp = 2.0, dt = 1e-4;
  PidController pid(PidGains{kp, plant_time_constant, 0.0}, -kInf, kInf);
  double y = 0.0, worst = 0.0;
  for (int k = 1; k <= 30000; ++k) {
    const double u = pid.Update(1.0 - y, 0.0, dt);
    y += dt * (-y + u) / plant_time_constant;
    const double t = k * dt;
    worst = std::max(worst, std::abs(y - (1.0 - std::exp(-kp * t / plant_time_constant))));
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(PidControllerTest, ProportionalAndDerivativeOnMeasurementTermsAreExact) {
  PidController pid(PidGains{3.0, 0.0, 0.5}, -kInf, kInf);
  // u = Kp (e - Td * measurement_rate) = 3 (0.2 - 0.5 * 0.4) = 0.
  EXPECT_DOUBLE_EQ(pid.Update(0.2, 0.4, 0.01), 3.0 * (0.2 - 0.5 * 0.4));
}

TEST(PidControllerTest, GivenSaturationWhenErrorPersistsThenIntegratorStaysBounded) {
  PidController pid(PidGains{1.0, 0.1, 0.0}, -1.0, 1.0);
  for (int k = 0; k < 100000; ++k) {
    EXPECT_LE(pid.Update(5.0, 0.0, 0.001), 1.0);
  }
  EXPECT_TRUE(pid.saturated());
  // The integral term never grew past what the output limit allows.
  EXPECT_LE(pid.integral_output(), 1.0);
  // So when the error reverses, the output leaves saturation at once.
  EXPECT_LT(pid.Update(-0.5, 0.0, 0.001), 1.0);
}

TEST(PidControllerTest, WithoutAntiWindupBoundTheIntegratorWouldHaveGrown) {
  // Same run with wide limits: the integral term reaches 5 / 0.1 * 100 = 5000.
  PidController pid(PidGains{1.0, 0.1, 0.0}, -kInf, kInf);
  for (int k = 0; k < 100000; ++k) pid.Update(5.0, 0.0, 0.001);
  EXPECT_NEAR(pid.integral_output(), 5000.0, 1e-6);
}

}  // namespace
}  // namespace ridgeline::gnc
