#include "gnc/navigation_ekf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "gnc/cascade_height_controller.h"
#include "gnc/paper_vertical_velocity_ekf.h"
#include "gnc/raw_range_estimator.h"
#include "world/random_stream.h"

namespace ridgeline::gnc {
namespace {

constexpr double kG = 9.81;
const Eigen::Matrix3d kLevel = Eigen::Matrix3d::Identity();

vehicle::ImuSample Imu(double time, double specific_force_z) {
  vehicle::ImuSample sample;
  sample.time_s = time;
  sample.specific_force_m_s2 = Eigen::Vector3d(0.0, 0.0, specific_force_z);
  return sample;
}

vehicle::RangeSample Range(double time, double range, bool valid = true) {
  vehicle::RangeSample sample;
  sample.time_s = time;
  sample.range_m = valid ? range : 0.0;
  sample.valid = valid;
  return sample;
}

TEST(NavigationEkfTest, GivenManySeededRunsThenNeesStaysInsideChiSquareBounds) {
  // Truth drawn from the filter's own model: accelerometer white noise q_a,
  // bias and terrain random walks, range and baro white noise.
  NavigationEkfConfig config;
  config.range_resolution_m = 0.0;
  config.range_scale_error = 0.0;
  const int runs = 50;
  const double dt = 1e-3, duration = 20.0;
  const int steps = static_cast<int>(duration / dt);
  const int check_every = 100;  // NEES every 0.1 s
  std::vector<double> nees_sum(static_cast<std::size_t>(steps / check_every) + 1, 0.0);
  for (int run = 0; run < runs; ++run) {
    RandomStream random(7, static_cast<std::uint64_t>(run), "test.nav_ekf.nees");
    NavigationEkf filter(config, kG);
    double z = 5.0, w = 0.0, bias = random.Normal(0.0, config.initial_bias_std_m_s2), terrain = 1.0;
    const double phase = random.Uniform(0.0, 6.28);
    filter.ResetVertical(z + random.Normal(0.0, 0.5), 0.5, w + random.Normal(0.0, 0.1), 0.1);
    const double accel_sigma = config.accel_noise_m_s2_sqrt_hz / std::sqrt(dt);
    for (int k = 1; k <= steps; ++k) {
      const double t = k * dt;
      const double a_true = 0.5 * std::sin(0.7 * t + phase);
      const double f = a_true + kG + bias + random.Normal(0.0, accel_sigma);
      z += w * dt + 0.5 * a_true * dt * dt;
      w += a_true * dt;
      bias += random.Normal(0.0, config.accel_bias_noise_m_s3_sqrt_hz * std::sqrt(dt));
      terrain += random.Normal(0.0, config.terrain_noise_m_sqrt_s * std::sqrt(dt));
      filter.Predict(Imu(t, f), kLevel, dt);
      if (k % 2 == 0) filter.FuseRange(Range(t, z - terrain + random.Normal(0.0, config.range_noise_std_m)), 1.0);
      if (k % 20 == 0) {
        vehicle::BarometerSample baro;
        baro.time_s = t;
        baro.altitude_m = z + random.Normal(0.0, config.barometer_noise_std_m);
        filter.FuseBarometer(baro);
      }
      if (k % check_every == 0) {
        const NavigationEkf::Vector error =
            filter.state() - NavigationEkf::Vector(z, w, bias, terrain);
        nees_sum[static_cast<std::size_t>(k / check_every)] += error.dot(filter.covariance().ldlt().solve(error));
      }
    }
  }
  // Average NEES over M runs of an n = 4 state: M * ANEES ~ chi2(M n).
  // 95% two-sided interval by the Wilson-Hilferty approximation.
  const double dof = 4.0 * runs;
  const auto chi2_quantile = [dof](double z_score) {
    const double c = 2.0 / (9.0 * dof);
    return dof * std::pow(1.0 - c + z_score * std::sqrt(c), 3);
  };
  const double low = chi2_quantile(-1.959964) / runs, high = chi2_quantile(1.959964) / runs;
  int inside = 0, checked = 0;
  double mean = 0.0;
  for (std::size_t i = 10; i < nees_sum.size(); ++i) {  // after the first second
    const double anees = nees_sum[i] / runs;
    inside += (anees >= low && anees <= high) ? 1 : 0;
    mean += anees;
    ++checked;
  }
  mean /= checked;
  std::cout << "ANEES bounds [" << low << ", " << high << "], inside " << inside << "/" << checked << ", mean " << mean << "\n";
  EXPECT_GE(static_cast<double>(inside) / checked, 0.90) << "low " << low << " high " << high << " mean " << mean;
  EXPECT_NEAR(mean, 4.0, 0.5);
}

/// Hovering at 1.9 m over flat ground with a 0.48 m box between t = 2 s and 4.4 s.
struct EdgeRun {
  double max_abs_velocity_m_s = 0.0;  ///< Over [1, 6] s.
  double terrain_after_up_m = std::nan("");    ///< Terrain estimate 0.1 s after the up edge.
  double terrain_after_down_m = std::nan("");  ///< ... after the down edge.
  long terrain_resets = 0;
};

EdgeRun FlyOverEdge(HeightEstimator* estimator, const NavigationEkf* nav, double box_height_m = 0.48) {
  RandomStream random(11, 0, "test.nav_ekf.edge");
  const double dt = 1e-3, accel_sigma = 2.9e-3 / std::sqrt(dt);
  EdgeRun result;
  for (int k = 1; k <= 6000; ++k) {
    const double t = k * dt;
    const double terrain = (t >= 2.0 && t < 4.4) ? box_height_m : 0.0;
    estimator->Predict(Imu(t, kG + random.Normal(0.0, accel_sigma)), kLevel, dt);
    if (k % 20 == 0) {
      vehicle::BarometerSample baro;
      baro.time_s = t;
      baro.altitude_m = 1.9 + random.Normal(0.0, 0.08);
      estimator->FuseBarometer(baro);
    }
    if (k % 5 == 0 || k % 5 == 2) {  // 400 Hz
      estimator->FuseRange(Range(t, 1.9 - terrain + random.Normal(0.0, 0.025)), 1.0);
    }
    if (t >= 1.0) result.max_abs_velocity_m_s = std::max(result.max_abs_velocity_m_s, std::abs(estimator->estimate().vertical_velocity_m_s));
    if (nav != nullptr && k == 2100) result.terrain_after_up_m = nav->state()[NavigationEkf::kTerrain];
    if (nav != nullptr && k == 4500) result.terrain_after_down_m = nav->state()[NavigationEkf::kTerrain];
  }
  result.terrain_resets = estimator->status().terrain_resets;
  return result;
}

TEST(NavigationEkfTest, GivenBoxEdgeThenTerrainStepsAndVerticalVelocityDoesNotSpike) {
  NavigationEkf nav(NavigationEkfConfig{}, kG);
  const EdgeRun run = FlyOverEdge(&nav, &nav);
  // Stated bound: |w_est| < 0.05 m/s throughout (truth w = 0), and no more
  // than 0.01 m/s above the same flight without the box (same noise draws).
  NavigationEkf no_box(NavigationEkfConfig{}, kG);
  const double baseline = FlyOverEdge(&no_box, &no_box, 0.0).max_abs_velocity_m_s;
  EXPECT_LT(run.max_abs_velocity_m_s, 0.05);
  EXPECT_LT(run.max_abs_velocity_m_s, baseline + 0.01);
  std::cout << "no-box max |w_est| " << baseline << " m/s\n";
  EXPECT_NEAR(run.terrain_after_up_m, 0.48, 0.06);
  EXPECT_NEAR(run.terrain_after_down_m, 0.0, 0.06);
  EXPECT_EQ(run.terrain_resets, 2);
  std::cout << "max |w_est| " << run.max_abs_velocity_m_s << " m/s; terrain 0.1 s after the edges " << run.terrain_after_up_m
            << ", " << run.terrain_after_down_m << " m\n";
  // The raw range differential, by contrast, sees the edge as a velocity spike.
  RawRangeEstimator raw{RawRangeConfig{}};
  EXPECT_GT(FlyOverEdge(&raw, nullptr).max_abs_velocity_m_s, 1.0);
}

/// Closed loop: the paper's cascade holding 1.9 m over flat ground through
/// the motor lag, fed by `estimator` from a rangefinder with glitches
/// (3% of samples: 0 m, +9 m offset, or uniform 0-20 m) and dropouts
/// (0.3 s of invalid samples every 3 s). Returns the worst |z - 1.9| after 1 s.
double WorstClearanceError(HeightEstimator* estimator) {
  RandomStream random(13, 0, "test.nav_ekf.glitch");
  const double dt = 1e-3, mass = 1.2, motor_lag = 0.153;
  ThrustLimits limits;
  limits.hover_thrust_n = mass * kG;
  limits.min_thrust_n = 0.2 * limits.hover_thrust_n;
  limits.max_thrust_n = 2.5 * limits.hover_thrust_n;
  CascadeHeightController controller(CascadeHeightConfig{}, limits);
  double z = 1.9, w = 0.0, thrust = limits.hover_thrust_n, command = thrust, worst = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    const double t = k * dt;
    thrust += dt * (command - thrust) / motor_lag;
    const double a = thrust / mass - kG;
    z += w * dt + 0.5 * a * dt * dt;
    w += a * dt;
    estimator->Predict(Imu(t, a + kG + random.Normal(0.0, 2.9e-3 / std::sqrt(dt))), kLevel, dt);
    if (k % 20 == 0) {
      vehicle::BarometerSample baro;
      baro.time_s = t;
      baro.altitude_m = z + random.Normal(0.0, 0.08);
      estimator->FuseBarometer(baro);
    }
    if (k % 5 == 0 || k % 5 == 2) {
      const bool dropout = std::fmod(t, 3.0) > 2.7;
      double range = z + random.Normal(0.0, 0.025);
      const double draw = random.Uniform();
      if (draw < 0.01) range = 0.0;
      else if (draw < 0.02) range += 9.0;
      else if (draw < 0.03) range = random.Uniform(0.0, 20.0);
      estimator->FuseRange(Range(t, range, !dropout && range >= 0.05), 1.0);
    }
    command = controller.Update(1.9, estimator->estimate(), dt).collective_thrust_n;
    if (t > 1.0) worst = std::max(worst, std::abs(z - 1.9));
  }
  return worst;
}

TEST(NavigationEkfTest, GivenRangeGlitchesAndDropoutsThenNavEkfHoldsClearanceWhileRawRangeDoesNot) {
  NavigationEkf nav(NavigationEkfConfig{}, kG);
  const double nav_worst = WorstClearanceError(&nav);
  RawRangeEstimator raw{RawRangeConfig{}};
  const double raw_worst = WorstClearanceError(&raw);
  EXPECT_LT(nav_worst, 0.10);
  EXPECT_GT(nav.status().range.rejected_count, 100);
  EXPECT_EQ(nav.status().terrain_resets, 0);
  EXPECT_GT(raw_worst, 3.0 * nav_worst);
  RecordProperty("nav_ekf_worst_m", std::to_string(nav_worst));
  RecordProperty("raw_range_worst_m", std::to_string(raw_worst));
  std::cout << "worst |z - 1.9|: nav_ekf " << nav_worst << " m, raw_range " << raw_worst << " m\n";
}

}  // namespace
}  // namespace ridgeline::gnc
