// Estimator cost per 1 kHz physics step, with the flight loop's sensor
// rates: IMU 1 kHz, range 400 Hz, barometer 50 Hz, magnetometer 100 Hz,
// GNSS 5 Hz (120 ms late). nav_ekf and paper_ekf side by side, so the
// figure to quote is their ratio; the per-step time is for the whole
// stack's budget of about 1 us per step (docs/performance.md).
//
//   build/release/benchmarks/navigation_ekf_benchmark [benchmark flags]

#include <benchmark/benchmark.h>

#include <cmath>

#include "gnc/navigation_ekf.h"
#include "gnc/paper_vertical_velocity_ekf.h"

namespace {

using namespace ridgeline;

template <class Estimator, class Config>
void FlyHover(benchmark::State& bench) {
  const double dt = 1e-3, g = 9.81;
  Estimator estimator(Config{}, g);
  estimator.InitialiseNavigation(Eigen::Vector3d(0.0, 0.0, 1.9), Eigen::Vector3d(0.5, 0.0, 0.0),
                                 Eigen::Quaterniond::Identity());
  long k = 0;
  for (auto _ : bench) {
    ++k;
    const double t = static_cast<double>(k) * dt;
    // Deterministic small wiggles instead of noise draws (the draws are the sensors' cost, not the filter's).
    const double wiggle = std::sin(0.37 * static_cast<double>(k));
    vehicle::ImuSample imu;
    imu.time_s = t;
    imu.angular_velocity_rad_s = Eigen::Vector3d(1e-3 * wiggle, -1e-3 * wiggle, 5e-4 * wiggle);
    imu.specific_force_m_s2 = Eigen::Vector3d(0.01 * wiggle, -0.01 * wiggle, g + 0.05 * wiggle);
    estimator.Predict(imu, dt);
    if (k % 5 == 0 || k % 5 == 2) {
      vehicle::RangeSample range;
      range.time_s = t;
      range.valid = true;
      range.range_m = 1.9 + 0.02 * wiggle;
      estimator.FuseRange(range, estimator.estimate().cos_tilt);
    }
    if (k % 20 == 0) {
      vehicle::BarometerSample baro;
      baro.time_s = t;
      baro.altitude_m = 1.9 + 0.05 * wiggle;
      estimator.FuseBarometer(baro);
    }
    if (k % 10 == 0) {
      vehicle::MagnetometerSample mag;
      mag.time_s = t;
      mag.field_body_gauss = Eigen::Vector3d(0.01 * wiggle, 0.195, -0.438);
      estimator.FuseMagnetometer(mag);
    }
    if (k % 200 == 0) {
      vehicle::GnssSample fix;
      fix.time_s = t;
      fix.measured_at_s = t - 0.12;
      fix.valid = true;
      fix.position_m = Eigen::Vector3d(0.5 * (t - 0.12), 0.1 * wiggle, 1.9);
      fix.velocity_m_s = Eigen::Vector3d(0.5, 0.0, 0.0);
      estimator.FuseGnss(fix);
    }
    benchmark::DoNotOptimize(estimator.estimate());
  }
  bench.SetItemsProcessed(bench.iterations());
}

void BM_NavigationEkfStep(benchmark::State& bench) { FlyHover<gnc::NavigationEkf, gnc::NavigationEkfConfig>(bench); }
void BM_PaperEkfStep(benchmark::State& bench) { FlyHover<gnc::PaperVerticalVelocityEkf, gnc::PaperEkfConfig>(bench); }

BENCHMARK(BM_NavigationEkfStep);
BENCHMARK(BM_PaperEkfStep);

}  // namespace

BENCHMARK_MAIN();
