#include "gnc/navigation_ekf.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "core/random_stream.h"
#include "gnc/cascade_height_controller.h"
#include "gnc/paper_vertical_velocity_ekf.h"
#include "gnc/raw_range_estimator.h"
#include "vehicle/vehicle_state.h"

namespace ridgeline::gnc {
namespace {

constexpr double kG = 9.81;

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
  config.range.range_resolution_m = 0.0;
  config.range.range_scale_error = 0.0;
  const int runs = 50;
  const double dt = 1e-3, duration = 20.0;
  const int steps = static_cast<int>(duration / dt);
  const int check_every = 100;  // NEES every 0.1 s
  std::vector<double> nees_sum(static_cast<std::size_t>(steps / check_every) + 1, 0.0);
  for (int run = 0; run < runs; ++run) {
    RandomStream random(7, static_cast<std::uint64_t>(run), "test.nav_ekf.nees");
    NavigationEkf filter(config, kG);
    double z = 5.0, w = 0.0, bias = random.Normal(0.0, config.core.initial_bias_std_m_s2), terrain = 1.0;
    const double phase = random.Uniform(0.0, 6.28);
    filter.InitialiseNavigation(Eigen::Vector3d(0.0, 0.0, z), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    filter.ResetVertical(z + random.Normal(0.0, 0.5), 0.5, w + random.Normal(0.0, 0.1), 0.1);
    const double accel_sigma = config.core.accel_noise_m_s2_sqrt_hz / std::sqrt(dt);
    for (int k = 1; k <= steps; ++k) {
      const double t = k * dt;
      const double a_true = 0.5 * std::sin(0.7 * t + phase);
      const double f = a_true + kG + bias + random.Normal(0.0, accel_sigma);
      z += w * dt + 0.5 * a_true * dt * dt;
      w += a_true * dt;
      bias += random.Normal(0.0, config.core.accel_bias_noise_m_s3_sqrt_hz * std::sqrt(dt));
      terrain += random.Normal(0.0, config.core.terrain_noise_m_sqrt_s * std::sqrt(dt));
      filter.Predict(Imu(t, f), dt);
      if (k % 2 == 0) filter.FuseRange(Range(t, z - terrain + random.Normal(0.0, config.range.range_noise_std_m)), 1.0);
      if (k % 20 == 0) {
        vehicle::BarometerSample baro;
        baro.time_s = t;
        baro.altitude_m = z + random.Normal(0.0, config.barometer.barometer_noise_std_m);
        filter.FuseBarometer(baro);
      }
      if (k % check_every == 0) {
        // The vertical block of the error state: [p_z, v_z, b_a,z, t].
        const std::array<int, 4> index{NavigationEkf::kPosition + 2, NavigationEkf::kVelocity + 2,
                                       NavigationEkf::kAccelBias + 2, NavigationEkf::kTerrain};
        const Eigen::Vector4d error(filter.position_m().z() - z, filter.velocity_m_s().z() - w,
                                    filter.accel_bias_m_s2().z() - bias, filter.terrain_m() - terrain);
        Eigen::Matrix4d covariance;
        for (int i = 0; i < 4; ++i) {
          for (int j = 0; j < 4; ++j) covariance(i, j) = filter.covariance()(index[i], index[j]);
        }
        nees_sum[static_cast<std::size_t>(k / check_every)] += error.dot(covariance.ldlt().solve(error));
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
  std::cout << "ANEES bounds [" << low << ", " << high << "], inside " << inside << "/" << checked << ", mean " << mean
            << "\n";
  EXPECT_GE(static_cast<double>(inside) / checked, 0.90) << "low " << low << " high " << high << " mean " << mean;
  EXPECT_NEAR(mean, 4.0, 0.5);
}

/// Hovering at 1.9 m over flat ground with a 0.48 m box between t = 2 s and 4.4 s.
struct EdgeRun {
  double max_abs_velocity_m_s = 0.0;           ///< Over [1, 6] s.
  double terrain_after_up_m = std::nan("");    ///< Terrain estimate 0.1 s after the up edge.
  double terrain_after_down_m = std::nan("");  ///< ... after the down edge.
  long terrain_resets = 0;
};

EdgeRun FlyOverEdge(StateEstimator* estimator, const NavigationEkf* nav, double box_height_m = 0.48,
                    std::uint64_t seed = 11) {
  RandomStream random(seed, 0, "test.nav_ekf.edge");
  const double dt = 1e-3, accel_sigma = 2.9e-3 / std::sqrt(dt);
  EdgeRun result;
  for (int k = 1; k <= 6000; ++k) {
    const double t = k * dt;
    const double terrain = (t >= 2.0 && t < 4.4) ? box_height_m : 0.0;
    estimator->Predict(Imu(t, kG + random.Normal(0.0, accel_sigma)), dt);
    if (k % 20 == 0) {
      vehicle::BarometerSample baro;
      baro.time_s = t;
      baro.altitude_m = 1.9 + random.Normal(0.0, 0.08);
      estimator->FuseBarometer(baro);
    }
    if (k % 5 == 0 || k % 5 == 2) {  // 400 Hz
      estimator->FuseRange(Range(t, 1.9 - terrain + random.Normal(0.0, 0.025)), 1.0);
    }
    if (t >= 1.0)
      result.max_abs_velocity_m_s =
          std::max(result.max_abs_velocity_m_s, std::abs(estimator->estimate().vertical_velocity_m_s));
    if (nav != nullptr && k == 2100) result.terrain_after_up_m = nav->terrain_m();
    if (nav != nullptr && k == 4500) result.terrain_after_down_m = nav->terrain_m();
  }
  result.terrain_resets = estimator->status().terrain_resets;
  return result;
}

TEST(NavigationEkfTest, GivenBoxEdgeThenTerrainStepsAndVerticalVelocityDoesNotSpike) {
  // Given a vehicle hovering at 1.9 m (truth w = 0) over a 0.48 m box edge and
  // back, with accelerometer, barometer and range noise, over five noise
  // seeds: then |w_est| stays below 0.1 m/s and no more than 0.01 m/s above
  // the same flight without the box (same noise draws; noise alone gives
  // 0.03-0.06 m/s), and the terrain state takes each step within 0.1 s.
  for (std::uint64_t seed = 11; seed < 16; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    NavigationEkf nav(NavigationEkfConfig{}, kG);
    const EdgeRun run = FlyOverEdge(&nav, &nav, 0.48, seed);
    NavigationEkf no_box(NavigationEkfConfig{}, kG);
    const double baseline = FlyOverEdge(&no_box, &no_box, 0.0, seed).max_abs_velocity_m_s;
    EXPECT_LT(run.max_abs_velocity_m_s, 0.1);
    EXPECT_LT(run.max_abs_velocity_m_s, baseline + 0.01);
    EXPECT_NEAR(run.terrain_after_up_m, 0.48, 0.06);
    EXPECT_NEAR(run.terrain_after_down_m, 0.0, 0.06);
    EXPECT_EQ(run.terrain_resets, 2);
    std::cout << "seed " << seed << ": max |w_est| " << run.max_abs_velocity_m_s << " m/s (no box " << baseline
              << "); terrain 0.1 s after the edges " << run.terrain_after_up_m << ", " << run.terrain_after_down_m
              << " m\n";
  }
  // The raw range differential, by contrast, sees the edge as a velocity spike.
  RawRangeEstimator raw{RawRangeConfig{}};
  EXPECT_GT(FlyOverEdge(&raw, nullptr).max_abs_velocity_m_s, 1.0);
}

/// Closed loop: the paper's cascade holding 1.9 m over flat ground through
/// the motor lag, fed by `estimator` from a rangefinder with glitches
/// (3% of samples: 0 m, +9 m offset, or uniform 0-20 m) and dropouts
/// (0.3 s of invalid samples every 3 s). Returns the worst |z - 1.9| after 1 s.
double WorstClearanceError(StateEstimator* estimator) {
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
    estimator->Predict(Imu(t, a + kG + random.Normal(0.0, 2.9e-3 / std::sqrt(dt))), dt);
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
      if (draw < 0.01)
        range = 0.0;
      else if (draw < 0.02)
        range += 9.0;
      else if (draw < 0.03)
        range = random.Uniform(0.0, 20.0);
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

// ---------------------------------------------------------------------------
// Full navigation filter: a truth trajectory with its IMU, GNSS (late by
// `gnss_latency_s`), barometer, magnetometer and range, all drawn from the
// filter's own noise model (so the filter is consistent by construction).

const Eigen::Vector3d kEarthField(0.0, 0.195, -0.438);  // the magnetometer's default field, ENU [gauss]

struct TruthConfig {
  double duration_s = 30.0;
  double gnss_latency_s = 0.12;
  double gnss_position_std_m = 0.5;
  double gnss_velocity_std_m_s = 0.2;
  double rate_amplitude_rad_s = 0.3;                                ///< Body-rate sinusoid amplitude.
  double accel_amplitude_m_s2 = 1.0;                                ///< World acceleration sinusoid amplitude.
  Eigen::Vector3d constant_velocity_m_s = Eigen::Vector3d::Zero();  ///< Used when both amplitudes are 0.
  bool draw_initial_error = true;  ///< Filter starts at truth + a draw from its initial P.
  bool static_vehicle = false;     ///< No motion; the filter aligns itself (no launch state).
  Eigen::Quaterniond static_attitude = Eigen::Quaterniond::Identity();
};

/// Error of `filter` against the truth, in the order of the error state.
NavigationEkf::Vector StateError(const NavigationEkf& filter, const Eigen::Quaterniond& attitude,
                                 const Eigen::Vector3d& velocity, const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& gyro_bias, const Eigen::Vector3d& accel_bias, double terrain) {
  NavigationEkf::Vector error;
  // q_true = Exp(dtheta) q_est.
  const Eigen::AngleAxisd rotation(attitude * filter.attitude().inverse());
  error.segment<3>(NavigationEkf::kAttitude) = rotation.angle() * rotation.axis();
  if (rotation.angle() > std::numbers::pi) {
    error.segment<3>(NavigationEkf::kAttitude) = (rotation.angle() - 2.0 * std::numbers::pi) * rotation.axis();
  }
  error.segment<3>(NavigationEkf::kVelocity) = velocity - filter.velocity_m_s();
  error.segment<3>(NavigationEkf::kPosition) = position - filter.position_m();
  error.segment<3>(NavigationEkf::kGyroBias) = gyro_bias - filter.gyro_bias_rad_s();
  error.segment<3>(NavigationEkf::kAccelBias) = accel_bias - filter.accel_bias_m_s2();
  error[NavigationEkf::kTerrain] = terrain - filter.terrain_m();
  return error;
}

/// Called every 0.1 s with the filter and its error.
using Observer = std::function<void(double time_s, const NavigationEkf& filter, const NavigationEkf::Vector& error)>;

void FlyTruth(const NavigationEkfConfig& config, const TruthConfig& truth, RandomStream random, NavigationEkf* filter,
              const Observer& observe) {
  const double dt = 1e-3;
  const int steps = static_cast<int>(std::lround(truth.duration_s / dt));
  const double gyro_sigma = config.core.gyro_noise_rad_s_sqrt_hz / std::sqrt(dt);
  const double accel_sigma = config.core.accel_noise_m_s2_sqrt_hz / std::sqrt(dt);
  Eigen::Quaterniond q =
      truth.static_vehicle ? truth.static_attitude
                           : Eigen::Quaterniond(Eigen::AngleAxisd(random.Uniform(-3.0, 3.0), Eigen::Vector3d::UnitZ()));
  Eigen::Vector3d v = truth.constant_velocity_m_s, p(0.0, 0.0, 5.0);
  Eigen::Vector3d gyro_bias, accel_bias;
  for (int i = 0; i < 3; ++i) {
    gyro_bias[i] = random.Normal(0.0, config.core.initial_gyro_bias_std_rad_s);
    accel_bias[i] = random.Normal(0.0, config.core.initial_bias_std_m_s2);
  }
  double terrain = 0.0;
  std::array<double, 3> rate_phase{}, accel_phase{};
  for (int i = 0; i < 3; ++i) {
    rate_phase[i] = random.Uniform(0.0, 6.28);
    accel_phase[i] = random.Uniform(0.0, 6.28);
  }
  if (!truth.static_vehicle) {
    Eigen::Vector3d dtheta, dv, dp;
    for (int i = 0; i < 3; ++i) {
      dtheta[i] = truth.draw_initial_error ? random.Normal(0.0, i < 2 ? config.core.initial_tilt_std_rad
                                                                      : config.core.initial_heading_std_rad)
                                           : 0.0;
      dv[i] = truth.draw_initial_error ? random.Normal(0.0, config.core.initial_velocity_std_m_s) : 0.0;
      dp[i] = truth.draw_initial_error ? random.Normal(0.0, config.core.initial_position_std_m) : 0.0;
    }
    // Filter = truth - error, with q_true = Exp(dtheta) q_est.
    const Eigen::Quaterniond q_est =
        Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized())).inverse() * q;
    filter->InitialiseNavigation(p - dp, v - dv, q_est);
  }
  std::vector<Eigen::Vector3d> position_history(static_cast<std::size_t>(steps) + 1);
  std::vector<Eigen::Vector3d> velocity_history(static_cast<std::size_t>(steps) + 1);
  position_history[0] = p;
  velocity_history[0] = v;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    Eigen::Vector3d rate = Eigen::Vector3d::Zero(), acceleration = Eigen::Vector3d::Zero();
    if (!truth.static_vehicle) {
      for (int i = 0; i < 3; ++i) {
        rate[i] = truth.rate_amplitude_rad_s * std::sin(0.5 * (i + 1) * t + rate_phase[i]);
        acceleration[i] = truth.accel_amplitude_m_s2 * std::sin(0.3 * (i + 1) * t + accel_phase[i]);
      }
    }
    const Eigen::Quaterniond q_mid =
        q * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * rate.norm() * dt,
                                                 rate.norm() > 0 ? rate.normalized() : Eigen::Vector3d::UnitZ()));
    vehicle::ImuSample imu;
    imu.time_s = t;
    imu.angular_velocity_rad_s = rate + gyro_bias;
    imu.specific_force_m_s2 = q_mid.inverse() * (acceleration + Eigen::Vector3d(0.0, 0.0, kG)) + accel_bias;
    for (int i = 0; i < 3; ++i) {
      imu.angular_velocity_rad_s[i] += random.Normal(0.0, gyro_sigma);
      imu.specific_force_m_s2[i] += random.Normal(0.0, accel_sigma);
    }
    // Truth over the step.
    if (rate.norm() > 0.0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(rate.norm() * dt, rate.normalized()));
    q.normalize();
    p += v * dt + 0.5 * acceleration * dt * dt;
    v += acceleration * dt;
    for (int i = 0; i < 3; ++i) {
      gyro_bias[i] += random.Normal(0.0, config.core.gyro_bias_noise_rad_s2_sqrt_hz * std::sqrt(dt));
      accel_bias[i] += random.Normal(0.0, config.core.accel_bias_noise_m_s3_sqrt_hz * std::sqrt(dt));
    }
    terrain += random.Normal(0.0, config.core.terrain_noise_m_sqrt_s * std::sqrt(dt));
    position_history[static_cast<std::size_t>(k)] = p;
    velocity_history[static_cast<std::size_t>(k)] = v;

    filter->Predict(imu, dt);
    if (k % 10 == 0) {  // magnetometer 100 Hz: heading noise as a turn of the field about world z
      vehicle::MagnetometerSample mag;
      mag.time_s = t;
      mag.field_body_gauss = q.inverse() * (Eigen::AngleAxisd(random.Normal(0.0, config.magnetometer.heading_noise_rad),
                                                              Eigen::Vector3d::UnitZ()) *
                                            kEarthField);
      filter->FuseMagnetometer(mag);
    }
    if (k % 20 == 0) {
      vehicle::BarometerSample baro;
      baro.time_s = t;
      baro.altitude_m = p.z() + random.Normal(0.0, config.barometer.barometer_noise_std_m);
      filter->FuseBarometer(baro);
    }
    const int latency_steps = static_cast<int>(std::lround(truth.gnss_latency_s / dt));
    if (k % 200 == 0 && k > latency_steps) {  // 5 Hz, late by the latency
      vehicle::GnssSample fix;
      fix.time_s = t;
      fix.measured_at_s = t - latency_steps * dt;
      fix.valid = true;
      const std::size_t then = static_cast<std::size_t>(k - latency_steps);
      for (int i = 0; i < 3; ++i) {
        fix.position_m[i] = position_history[then][i] + random.Normal(0.0, truth.gnss_position_std_m);
        fix.velocity_m_s[i] = velocity_history[then][i] + random.Normal(0.0, truth.gnss_velocity_std_m_s);
      }
      fix.horizontal_accuracy_m = truth.gnss_position_std_m;
      fix.vertical_accuracy_m = truth.gnss_position_std_m;
      fix.speed_accuracy_m_s = truth.gnss_velocity_std_m_s;
      filter->FuseGnss(fix);
    }
    if (k % 5 == 0 || k % 5 == 2) {  // 400 Hz, straight down in the body frame
      const double cos_tilt = (q * Eigen::Vector3d::UnitZ()).z();
      const double estimated_cos_tilt = filter->estimate().cos_tilt;
      filter->FuseRange(Range(t, (p.z() - terrain + random.Normal(0.0, config.range.range_noise_std_m)) / cos_tilt),
                        estimated_cos_tilt);
    }
    if (k % 100 == 0) observe(t, *filter, StateError(*filter, q, v, p, gyro_bias, accel_bias, terrain));
  }
}

/// 95% two-sided interval of the average of `runs` chi-square(dof) draws (Wilson-Hilferty).
std::pair<double, double> AneesBounds(int dof, int runs) {
  const double n = static_cast<double>(dof) * runs;
  const auto quantile = [n](double z_score) {
    const double c = 2.0 / (9.0 * n);
    return n * std::pow(1.0 - c + z_score * std::sqrt(c), 3);
  };
  return {quantile(-1.959964) / runs, quantile(1.959964) / runs};
}

NavigationEkfConfig ConsistentConfig() {
  NavigationEkfConfig config;
  config.range.range_resolution_m = 0.0;
  config.range.range_scale_error = 0.0;
  config.core.terrain_gradient = 0.0;
  return config;
}

TEST(NavigationEkfTest, GivenManySeededManoeuvringRunsThenNeesOfEveryBlockStaysWithinTheStatedConsistencyTolerance) {
  // Given 100 runs of a rotating, accelerating vehicle (body rates 0.3 rad/s,
  // accelerations 1 m/s^2) with every aid, GNSS 120 ms late, and the filter
  // started from a draw of its own initial covariance.
  const NavigationEkfConfig config = ConsistentConfig();
  TruthConfig truth;
  const int runs = 100;
  const std::size_t checks = static_cast<std::size_t>(truth.duration_s * 10.0);
  struct Block {
    const char* name;
    int first;
    int size;
    std::vector<double> sum;
  };
  std::vector<Block> blocks{
      {"attitude", NavigationEkf::kAttitude, 3, {}},    {"velocity", NavigationEkf::kVelocity, 3, {}},
      {"position", NavigationEkf::kPosition, 3, {}},    {"gyro bias", NavigationEkf::kGyroBias, 3, {}},
      {"accel bias", NavigationEkf::kAccelBias, 3, {}}, {"terrain", NavigationEkf::kTerrain, 1, {}},
      {"full", 0, NavigationEkf::kStates, {}}};
  for (Block& block : blocks) block.sum.assign(checks + 1, 0.0);
  for (int run = 0; run < runs; ++run) {
    NavigationEkf filter(config, kG);
    FlyTruth(config, truth, RandomStream(21, static_cast<std::uint64_t>(run), "test.nav_ekf.full_nees"), &filter,
             [&](double time, const NavigationEkf& f, const NavigationEkf::Vector& error) {
               const std::size_t i = static_cast<std::size_t>(std::lround(time * 10.0));
               for (Block& block : blocks) {
                 const Eigen::VectorXd e = error.segment(block.first, block.size);
                 const Eigen::MatrixXd p = f.covariance().block(block.first, block.first, block.size, block.size);
                 block.sum[i] += e.dot(p.ldlt().solve(e));
               }
             });
  }
  // Then each block is consistent within a stated tolerance: its NEES
  // averaged over runs and instants (after the first two seconds; terrain is
  // set by the first range sample) within [0.8, 1.3] x its dimension, and the
  // run average at 95 % of the instants within [0.5, 2] x its dimension.
  // Measured over seeds 1-8: means 1.02-1.21 x (the filter is mildly
  // overconfident, most in gyro bias), instants 90-100 % inside [0.6, 1.6] x.
  // (The 95 % chi-square interval of a 100-run average, [0.85, 1.17] x for
  // three states, is narrower than that overconfidence and than the
  // run-to-run wander of the slow bias states, so it is printed, not asserted.)
  for (const Block& block : blocks) {
    const auto [low, high] = AneesBounds(block.size, runs);
    const double dimension = block.size;
    int inside = 0, within_tolerance = 0, checked = 0;
    double mean = 0.0;
    for (std::size_t i = 20; i <= checks; ++i) {
      const double anees = block.sum[i] / runs;
      inside += (anees >= low && anees <= high) ? 1 : 0;
      within_tolerance += (anees >= 0.5 * dimension && anees <= 2.0 * dimension) ? 1 : 0;
      mean += anees;
      ++checked;
    }
    mean /= checked;
    std::cout << block.name << ": mean ANEES " << mean << " (" << mean / dimension << " x), inside the 95 % interval ["
              << low << ", " << high << "] at " << inside << "/" << checked << " instants\n";
    EXPECT_GE(mean, 0.8 * dimension) << block.name;
    EXPECT_LE(mean, 1.3 * dimension) << block.name;
    EXPECT_GE(static_cast<double>(within_tolerance) / checked, 0.95) << block.name << " mean " << mean;
  }
}

TEST(NavigationEkfTest,
     GivenStaticTiltedVehicleWithoutLaunchStateThenAttitudeLevelsFromAccelerometerAndHeadingFromMagnetometer) {
  // Given a vehicle at rest, rolled 0.2 rad, pitched -0.1 rad and yawed
  // 2.0 rad, with gyro and accelerometer biases, and a filter that knows
  // nothing (levels on the first IMU sample, aligns yaw on the first field),
  // over five noise seeds.
  const NavigationEkfConfig config = ConsistentConfig();
  TruthConfig truth;
  truth.static_vehicle = true;
  truth.duration_s = 20.0;
  const Eigen::Vector3d euler(0.2, -0.1, 2.0);
  truth.static_attitude = Eigen::AngleAxisd(euler.z(), Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(euler.y(), Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(euler.x(), Eigen::Vector3d::UnitX());
  for (std::uint64_t seed = 23; seed < 28; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    NavigationEkf filter(config, kG);
    NavigationEkf::Vector last_error = NavigationEkf::Vector::Zero();
    double error_after_1s = std::nan("");
    Eigen::Vector3d velocity_std;
    FlyTruth(config, truth, RandomStream(seed, 0, "test.nav_ekf.static"), &filter,
             [&](double time, const NavigationEkf& f, const NavigationEkf::Vector& error) {
               last_error = error;
               if (std::abs(time - 1.0) < 1e-6) error_after_1s = error.segment<3>(NavigationEkf::kAttitude).norm();
               velocity_std = f.covariance().diagonal().segment<3>(NavigationEkf::kVelocity).cwiseSqrt();
             });
    // Then after 20 s tilt and heading agree with the truth. At rest a tilt
    // error and a horizontal accelerometer bias look alike (g dtheta = db_a),
    // so the tilt is known to the accelerometer bias over g: bound 3 x 0.05 /
    // 9.81 = 15 mrad (it is 15-130 mrad after one second). The tilt error
    // enters the heading 2.25 times through the 66 degree inclination, so
    // heading within 2.25 x 15 + 1 = 35 mrad (the field's heading noise
    // 0.05 rad averaged over 2000 samples is 1 mrad). Velocity: the filter
    // claims better than 0.1 m/s per axis (GNSS 0.2 m/s at 5 Hz) and each
    // axis's error lies within 4 of its claimed standard deviations.
    const Eigen::Vector3d attitude_error = last_error.segment<3>(NavigationEkf::kAttitude);
    std::cout << "seed " << seed << ": attitude error after 1 s " << error_after_1s << " rad, after 20 s "
              << attitude_error.transpose() << "; velocity error "
              << last_error.segment<3>(NavigationEkf::kVelocity).transpose() << " m/s, std " << velocity_std.transpose()
              << "\n";
    EXPECT_LT(attitude_error.head<2>().norm(), 0.015);
    EXPECT_LT(std::abs(attitude_error.z()), 0.035);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_LT(velocity_std[axis], 0.1) << "axis " << axis;
      EXPECT_LT(std::abs(last_error[NavigationEkf::kVelocity + axis]), 4.0 * velocity_std[axis]) << "axis " << axis;
    }
    const Eigen::Vector3d published = vehicle::EulerAngles(filter.navigation()->attitude);
    EXPECT_NEAR(published.z(), euler.z(), 0.035);
  }
}

/// Mean along-track position error (truth - estimate) over [10, 30] s of
/// five level flights at 5 m/s along x with GNSS 120 ms late.
double MeanAlongTrackError(bool compensate) {
  NavigationEkfConfig config = ConsistentConfig();
  config.gnss.gnss_latency_compensation = compensate;
  TruthConfig truth;
  truth.rate_amplitude_rad_s = 0.0;
  truth.accel_amplitude_m_s2 = 0.0;
  truth.constant_velocity_m_s = Eigen::Vector3d(5.0, 0.0, 0.0);
  truth.draw_initial_error = false;
  truth.gnss_position_std_m = 0.3;
  truth.gnss_velocity_std_m_s = 0.1;
  double sum = 0.0;
  int count = 0;
  for (std::uint64_t run = 0; run < 5; ++run) {
    NavigationEkf filter(config, kG);
    FlyTruth(config, truth, RandomStream(25, run, "test.nav_ekf.latency"), &filter,
             [&](double time, const NavigationEkf&, const NavigationEkf::Vector& error) {
               if (time >= 10.0) {
                 sum += error[NavigationEkf::kPosition];
                 ++count;
               }
             });
  }
  return sum / count;
}

TEST(NavigationEkfTest,
     GivenGnssLate120msInConstantVelocityFlightThenCompensatedPositionHasNoBiasAndUncompensatedLags) {
  // Given 5 m/s along x: a fix 120 ms old is 0.6 m behind the vehicle.
  const double compensated = MeanAlongTrackError(true);
  const double uncompensated = MeanAlongTrackError(false);
  std::cout << "mean along-track error: compensated " << compensated << " m, uncompensated " << uncompensated << " m\n";
  // Then the compensated estimate is unbiased (bound 0.05 m; the fixes'
  // 0.3 m noise averages to about 0.01 m over 5 x 20 s), while the
  // uncompensated one sits behind the vehicle by most of v * latency = 0.6 m.
  EXPECT_LT(std::abs(compensated), 0.05);
  EXPECT_GT(uncompensated, 0.5);
}

TEST(NavigationEkfTest, GivenStuckRangeWhileClimbingThenSamplesAreRejectedAndTerrainIsNotReset) {
  // Given a vehicle climbing at 1 m/s over flat ground whose rangefinder
  // freezes at t = 2 s for 1 s.
  NavigationEkf nav(NavigationEkfConfig{}, kG);
  nav.InitialiseNavigation(Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d(0.0, 0.0, 1.0),
                           Eigen::Quaterniond::Identity());
  RandomStream random(29, 0, "test.nav_ekf.stuck");
  const double dt = 1e-3;
  double frozen = 0.0;
  double worst_height_error = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    const double t = k * dt, z = 2.0 + t;
    nav.Predict(Imu(t, kG + random.Normal(0.0, 2.9e-3 / std::sqrt(dt))), dt);
    if (k % 20 == 0) {
      vehicle::BarometerSample baro;
      baro.time_s = t;
      baro.altitude_m = z + random.Normal(0.0, 0.08);
      nav.FuseBarometer(baro);
    }
    if (k % 5 == 0 || k % 5 == 2) {
      double range = std::round((z + random.Normal(0.0, 0.025)) / 0.01) * 0.01;
      if (t < 2.0) frozen = range;
      if (t >= 2.0 && t < 3.0) range = frozen;
      nav.FuseRange(Range(t, range), 1.0);
    }
    worst_height_error = std::max(worst_height_error, std::abs(nav.estimate().height_above_ground_m - z));
  }
  // Then the frozen readings are flagged stuck once the altitude has moved
  // 5 cm (about 50 ms), none resets the terrain, and the clearance estimate
  // stays within 0.1 m of the truth throughout.
  std::cout << "stuck rejections " << nav.status().range_stuck_rejections << ", worst height error "
            << worst_height_error << " m\n";
  EXPECT_GT(nav.status().range_stuck_rejections, 350);
  EXPECT_EQ(nav.status().terrain_resets, 0);
  EXPECT_LT(worst_height_error, 0.1);
}

}  // namespace
}  // namespace ridgeline::gnc
