#include "vehicle/gnss.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/sample_delay.h"

namespace ridgeline::vehicle {
namespace {

GnssConfig NoiselessConfig() {
  GnssConfig config;
  config.horizontal_noise_std_m = config.vertical_noise_std_m = 0.0;
  config.horizontal_bias_std_m = config.vertical_bias_std_m = 0.0;
  config.velocity_noise_std_m_s = 0.0;
  return config;
}

/// Flies x(t) = 1 + 2 t through the 1 kHz step loop and collects delivered fixes.
std::vector<std::pair<double, GnssSample>> FlyRamp(const GnssConfig& config, double dt_s, double duration_s) {
  Gnss gnss(config, RandomStream(4, 0, "sensors.gnss"));
  SampleDelay<GnssSample> delay(SampleDelay<GnssSample>::CapacityFor(config.rate_hz, config.latency_s));
  std::vector<std::pair<double, GnssSample>> delivered;
  const auto steps = static_cast<long>(std::llround(duration_s / dt_s));
  for (long k = 0; k <= steps; ++k) {
    VehicleState state;
    state.time_s = static_cast<double>(k) * dt_s;
    state.position_m = Eigen::Vector3d(1.0 + 2.0 * state.time_s, 0.0, 3.0);
    state.velocity_m_s = Eigen::Vector3d(2.0, 0.0, 0.0);
    if (gnss.Due(state.time_s)) {
      const GnssSample fix = gnss.Measure(state);
      delay.Push(fix, fix.time_s);
    }
    GnssSample out;
    while (delay.Pop(state.time_s, &out)) delivered.emplace_back(state.time_s, out);
  }
  return delivered;
}

TEST(GnssTest, GivenDefaultLatencyWhenFlyingAtOneKilohertzThenFixesArriveExactlyOneTwentyMillisecondsLate) {
  const GnssConfig config = NoiselessConfig();
  const double dt = 0.001;
  const auto delivered = FlyRamp(config, dt, 10.0);
  // 5 Hz for 10 s: fixes measured at 0, 0.2, ..., 9.8 arrive by 9.92 s (50), the one at 10.0 s has not.
  ASSERT_EQ(delivered.size(), 50u);
  for (std::size_t i = 0; i < delivered.size(); ++i) {
    const auto& [arrival, fix] = delivered[i];
    EXPECT_NEAR(fix.measured_at_s, 0.2 * static_cast<double>(i), 1e-9);
    const double age = arrival - fix.measured_at_s;
    EXPECT_GE(age, config.latency_s - 1e-9);
    EXPECT_LT(age, config.latency_s + dt);
    // The fix describes the truth at its measurement time, not at arrival.
    EXPECT_NEAR(fix.position_m.x(), 1.0 + 2.0 * fix.measured_at_s, 1e-9);
    EXPECT_TRUE(fix.valid);
  }
}

TEST(GnssTest, GivenLatencyNotAMultipleOfTheStepThenArrivalIsTheNextStep) {
  GnssConfig config = NoiselessConfig();
  config.latency_s = 0.1234;
  const double dt = 0.001;
  for (const auto& [arrival, fix] : FlyRamp(config, dt, 5.0)) {
    EXPECT_GE(arrival - fix.measured_at_s, 0.1234 - 1e-9);
    EXPECT_LT(arrival - fix.measured_at_s, 0.1234 + dt);
  }
}

TEST(GnssTest, GivenOutageWindowThenFixesMeasuredInsideAreInvalid) {
  GnssConfig config = NoiselessConfig();
  config.outage_windows_s = {{2.0, 3.0}};
  for (const auto& [arrival, fix] : FlyRamp(config, 0.001, 6.0)) {
    const bool inside = fix.measured_at_s >= 2.0 - 1e-9 && fix.measured_at_s <= 3.0 + 1e-9;
    EXPECT_EQ(fix.valid, !inside) << fix.measured_at_s;
  }
}

TEST(GnssTest, GivenDefaultNoiseThenPositionErrorHasWhitePlusBiasSpread) {
  const GnssConfig config;
  // Across many flights the total horizontal error has sigma hypot(0.3, 0.95).
  double square = 0.0;
  const int flights = 3000;
  for (int flight = 0; flight < flights; ++flight) {
    Gnss gnss(config, RandomStream(8, static_cast<std::uint64_t>(flight), "sensors.gnss"));
    const GnssSample first = gnss.Measure(VehicleState{});
    square += first.position_m.x() * first.position_m.x();
  }
  const double sigma = std::sqrt(square / flights);
  EXPECT_NEAR(sigma, std::hypot(0.3, 0.95), 0.05 * std::hypot(0.3, 0.95));
}

// The bias alone (white noise off) is a first-order Gauss-Markov process with
// the documented 60 s correlation time: the regression slope of the fix at lag
// L on the first fix is exp(-L / 60 s). Its standard error over n flights is
// sqrt(1 - rho^2) / sqrt(n); the tolerance is 4 of them (0.0061 at 0.2 s,
// 0.058 at 30 s). Catches a wrong correlation time: 4 s gives 0.951 and
// 0.00055, 45 s gives 0.9956 and 0.51.
TEST(GnssTest, GivenBiasOnlyThenItsAutocorrelationDecaysWithTheSixtySecondTimeConstant) {
  constexpr double kDocumentedTimeConstantS = 60.0;
  GnssConfig config;
  config.horizontal_noise_std_m = config.vertical_noise_std_m = 0.0;
  const int flights = 3000, lags = 150;  // 5 Hz: 150 fixes = 30 s
  double first_square = 0.0, lag1_product = 0.0, lag_far_product = 0.0;
  for (int flight = 0; flight < flights; ++flight) {
    Gnss gnss(config, RandomStream(8, static_cast<std::uint64_t>(flight), "sensors.gnss.bias"));
    VehicleState state;
    const double first = gnss.Measure(state).position_m.x();
    first_square += first * first;
    for (int k = 1; k <= lags; ++k) {
      state.time_s = 0.2 * k;
      const double x = gnss.Measure(state).position_m.x();
      if (k == 1) lag1_product += first * x;
      if (k == lags) lag_far_product += first * x;
    }
  }
  const auto expect_slope = [&](double product, double lag_s) {
    const double rho = std::exp(-lag_s / kDocumentedTimeConstantS);
    const double standard_error = std::sqrt((1.0 - rho * rho) / flights);
    EXPECT_NEAR(product / first_square, rho, 4.0 * standard_error) << "lag " << lag_s << " s";
  };
  expect_slope(lag1_product, 0.2);
  expect_slope(lag_far_product, 0.2 * lags);
}

TEST(GnssTest, GivenRandomOutageRateThenOnsetsOccurAtThatRate) {
  GnssConfig config = NoiselessConfig();
  config.outage_rate_per_s = 0.05;
  config.outage_duration_s = 2.0;
  Gnss gnss(config, RandomStream(2, 0, "sensors.gnss"));
  int onsets = 0;
  double clear_time = 0.0;
  bool previous_valid = true;
  const int fixes = 200000;  // 40000 s of fixes
  for (int k = 0; k < fixes; ++k) {
    VehicleState state;
    state.time_s = 0.2 * k;
    const GnssSample fix = gnss.Measure(state);
    if (previous_valid) {
      clear_time += 0.2;
      if (!fix.valid) ++onsets;
    }
    previous_valid = fix.valid;
  }
  // Onsets per second of outage-free time; Poisson count ~1700, 1 sigma ~2.4 %.
  EXPECT_NEAR(onsets / clear_time, 0.05, 0.1 * 0.05);
}

TEST(GnssTest, GivenBadParametersThenValidateNamesThePath) {
  GnssConfig config;
  config.rate_hz = 5000.0;
  config.horizontal_noise_std_m = -1.0;
  config.outage_windows_s = {{3.0, 2.0}};
  const FieldErrors errors = config.Validate(1000.0);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].path, "rate_hz");
  EXPECT_EQ(errors[1].path, "horizontal_noise_std_m");
  EXPECT_EQ(errors[2].path, "outage_windows_s/0/1");
}

}  // namespace
}  // namespace ridgeline::vehicle
