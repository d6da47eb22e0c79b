#include "vehicle/wind_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace ridgeline::vehicle {
namespace {

/// In-place iterative radix-2 FFT (size a power of two).
void Fft(std::vector<std::complex<double>>* data) {
  std::vector<std::complex<double>>& a = *data;
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t length = 2; length <= n; length <<= 1) {
    const double angle = -2.0 * std::numbers::pi / static_cast<double>(length);
    const std::complex<double> root(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += length) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < length / 2; ++k) {
        const std::complex<double> even = a[i + k];
        const std::complex<double> odd = a[i + k + length / 2] * w;
        a[i + k] = even + odd;
        a[i + k + length / 2] = even - odd;
        w *= root;
      }
    }
  }
}

/// Welch estimate (Hann window, no overlap) of the one-sided PSD [unit^2/Hz].
std::vector<double> WelchPsd(const std::vector<double>& signal, std::size_t segment, double rate_hz) {
  if (segment == 0) throw std::invalid_argument("WelchPsd: empty segment");
  std::vector<double> psd(segment / 2 + 1, 0.0);
  std::vector<double> window(segment);
  double window_power = 0.0;
  for (std::size_t i = 0; i < segment; ++i) {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(segment)));
    window_power += window[i] * window[i];
  }
  const std::size_t segments = signal.size() / segment;
  std::vector<std::complex<double>> buffer(segment);
  for (std::size_t s = 0; s < segments; ++s) {
    for (std::size_t i = 0; i < segment; ++i) buffer[i] = signal[s * segment + i] * window[i];
    Fft(&buffer);
    for (std::size_t k = 0; k < psd.size(); ++k) {
      psd[k] += 2.0 * std::norm(buffer[k]) / (rate_hz * window_power * static_cast<double>(segments));
    }
  }
  return psd;
}

/// MIL-F-8785C low-altitude Dryden model written out here, independently of
/// LowAltitudeDryden and DrydenSpectrum (the standard's low-altitude forms,
/// h in ft above 10 ft): sigma_w = 0.1 W20, sigma_u = sigma_v =
/// sigma_w / (0.177 + 0.000823 h)^0.4, L_w = h, L_u = L_v = h / (0.177 +
/// 0.000823 h)^1.2, and with Omega = omega / V
///   Phi_u(omega) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u Omega)^2),
///   Phi_v,w(omega) = sigma^2 (L / (pi V)) (1 + 3 (L Omega)^2) / (1 + (L Omega)^2)^2,
/// one-sided in (m/s)^2 / (rad/s).
double MilF8785cSpectrum(int channel, double w20_m_s, double height_m, double airspeed_m_s, double omega_rad_s) {
  const double foot = 0.3048;
  const double h_ft = height_m / foot;
  const double sigma_w = 0.1 * w20_m_s;
  const double sigma_uv = sigma_w / std::pow(0.177 + 0.000823 * h_ft, 0.4);
  const double length_uv = h_ft / std::pow(0.177 + 0.000823 * h_ft, 1.2) * foot;
  const double length_w = height_m;
  if (channel == 0) {
    const double x = length_uv * omega_rad_s / airspeed_m_s;
    return sigma_uv * sigma_uv * 2.0 * length_uv / (std::numbers::pi * airspeed_m_s) / (1.0 + x * x);
  }
  const double sigma = channel == 1 ? sigma_uv : sigma_w;
  const double length = channel == 1 ? length_uv : length_w;
  const double x = length * omega_rad_s / airspeed_m_s;
  return sigma * sigma * length / (std::numbers::pi * airspeed_m_s) * (1.0 + 3.0 * x * x) /
         ((1.0 + x * x) * (1.0 + x * x));
}

TEST(DrydenTest, GivenLowAltitudeFormThenIntensitiesAndScalesMatchHandValuesAt50Feet) {
  WindConfig config;
  config.turbulence_w20_m_s = 10.0;
  const DrydenParameters p = LowAltitudeDryden(config, 50.0 * 0.3048);
  EXPECT_NEAR(p.sigma_w_m_s, 1.0, 1e-12);
  EXPECT_NEAR(p.sigma_u_m_s, 1.8386451185, 1e-9);  // 1 / (0.177 + 0.000823 x 50)^0.4
  EXPECT_NEAR(p.length_w_m, 15.24, 1e-9);
  EXPECT_NEAR(p.length_u_m, 94.728073748, 1e-6);  // 50 ft / (0.21815)^1.2
  // Below 10 ft the form is held at 10 ft.
  const DrydenParameters low = LowAltitudeDryden(config, 0.5);
  EXPECT_NEAR(low.length_w_m, 3.048, 1e-9);
}

// Given W20 = 10 m/s at 5 m height and 10 m/s airspeed (L_u / V = 3.7 s,
// L_w / V = 0.5 s), 32 segments of 65.5 s at 1 kHz: in octave bands from
// 0.125 Hz to 32 Hz the Welch PSD of each channel matches the Dryden form.
// Tolerance per band: 4 sigma of the Welch estimate, sigma = sqrt(1.5 /
// (bins x segments)) (1.5 for the Hann window's bin correlation), plus 2 %
// for the discretisation (order dt / tau = 0.2 %): 32 % in the lowest band,
// 4 % at 16-32 Hz. Over seeds 21..25 the worst deviation was 18 % in the
// lowest band and 7 % from 0.5 Hz up (docs/vehicle.md). A missing
// sqrt(3) term, a wrong L / V or a wrong sigma moves some band by more than 30 %.
// The expected spectrum is the standard's form above, not the production
// DrydenSpectrum / LowAltitudeDryden pair, so an error shared by the shaping
// filters and those functions (e.g. sigma_v set to sigma_w) is caught.
TEST(DrydenTest, GivenTurbulenceThenEachChannelsPowerSpectrumMatchesTheDrydenModel) {
  WindConfig config;
  config.turbulence_w20_m_s = 10.0;
  const double dt = 0.001, height = 5.0, airspeed = 10.0;
  WindModel wind(config, dt, RandomStream(21, 0, "wind"));
  const std::size_t segment = 65536, segments = 32;
  std::array<std::vector<double>, 3> channels;
  for (auto& channel : channels) channel.reserve(segment * segments);
  const Eigen::Vector3d vehicle_velocity(airspeed, 0.0, 0.0);
  for (std::size_t k = 0; k < segment * segments; ++k) {
    wind.Update(static_cast<double>(k) * dt, height, vehicle_velocity);
    for (int c = 0; c < 3; ++c) channels[static_cast<std::size_t>(c)].push_back(wind.turbulence_uvw_m_s()[c]);
  }
  const double rate = 1.0 / dt;
  const double bin_hz = rate / static_cast<double>(segment);
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> psd = WelchPsd(channels[static_cast<std::size_t>(c)], segment, rate);
    for (int octave = 0; octave < 8; ++octave) {  // bands [0.125, 0.25) .. [16, 32) Hz
      const double low = std::ldexp(0.125, octave);
      double measured = 0.0, model = 0.0, bins = 0.0;
      for (std::size_t k = 0; k < psd.size(); ++k) {
        const double f = static_cast<double>(k) * bin_hz;
        if (f < low || f >= 2.0 * low) continue;
        measured += psd[k];
        bins += 1.0;
        // One-sided in Hz: P(f) = 2 pi Phi(omega = 2 pi f).
        model += 2.0 * std::numbers::pi *
                 MilF8785cSpectrum(c, config.turbulence_w20_m_s, height, airspeed, 2.0 * std::numbers::pi * f);
      }
      const double tolerance = 4.0 * std::sqrt(1.5 / (bins * static_cast<double>(segments))) + 0.02;
      EXPECT_NEAR(measured / model, 1.0, tolerance) << "channel " << c << " band " << low << " Hz";
    }
  }
}

TEST(DrydenTest, GivenAClimbFromBelowTheFloorThenTheIntensityFollowsTheNewHeight) {
  // sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4 [h in ft]: 1.96 sigma_w at
  // the 10 ft floor, 1.005 sigma_w at 300 m. The low-altitude parameters are
  // kept while the clamped height stays put; a climb must change them.
  WindConfig config;
  config.turbulence_w20_m_s = 10.0;
  const double dt = 0.001;
  WindModel wind(config, dt, RandomStream(22, 0, "wind"));
  const Eigen::Vector3d vehicle_velocity(10.0, 0.0, 0.0);
  long k = 0;
  const auto u_spread = [&](double height_m, long steps) {
    double sum = 0.0;
    double squares = 0.0;
    for (long n = 0; n < steps; ++n, ++k) {
      wind.Update(static_cast<double>(k) * dt, height_m, vehicle_velocity);
      const double u = wind.turbulence_uvw_m_s().x();
      sum += u;
      squares += u * u;
    }
    const double mean = sum / static_cast<double>(steps);
    return std::sqrt(squares / static_cast<double>(steps) - mean * mean);
  };
  const double sigma_w = 0.1 * config.turbulence_w20_m_s;
  const double low = u_spread(1.0, 400'000);
  wind.Update(static_cast<double>(k++) * dt, 300.0, vehicle_velocity);
  u_spread(300.0, 200'000);  // forgets the low-altitude state: L_u / V is about 30 s at 300 m
  const double high = u_spread(300.0, 1'200'000);
  EXPECT_NEAR(low / sigma_w, LowAltitudeDryden(config, 1.0).sigma_u_m_s / sigma_w, 0.25);
  EXPECT_NEAR(high / sigma_w, LowAltitudeDryden(config, 300.0).sigma_u_m_s / sigma_w, 0.3);
  EXPECT_GT(low / high, 1.4);
}

TEST(GustTest, GivenScheduledGustThenWindFollowsOneMinusCosineShape) {
  WindConfig config;
  config.gusts.push_back(GustSpec{2.0, 1.0, {3.0, -1.0, 0.5}});
  WindModel wind(config, 0.001, RandomStream(1));
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.001 * k;
    const Eigen::Vector3d value = wind.Update(t, 2.0, Eigen::Vector3d::Zero());
    const double shape = (t >= 2.0 && t <= 3.0) ? 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (t - 2.0))) : 0.0;
    EXPECT_NEAR((value - shape * Eigen::Vector3d(3.0, -1.0, 0.5)).norm(), 0.0, 1e-12) << t;
  }
  EXPECT_NEAR(wind.ScheduledGust(2.5).x(), 3.0, 1e-12);   // peak mid-gust
  EXPECT_NEAR(wind.ScheduledGust(2.25).x(), 1.5, 1e-12);  // half amplitude a quarter in
}

TEST(GustTest, GivenMeanWindThenItBlowsTowardTheConfiguredDirection) {
  WindConfig config;
  config.mean_speed_m_s = 4.0;
  config.mean_direction_deg = 90.0;
  WindModel wind(config, 0.001, RandomStream(1));
  const Eigen::Vector3d value = wind.Update(0.0, 2.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR((value - Eigen::Vector3d(0.0, 4.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(GustTest, GivenRandomGustRateThenGustsStartAtThatRateWithBoundedPeaks) {
  WindConfig config;
  config.random_gust_rate_per_s = 0.1;
  config.random_gust_duration_s = 1.0;
  config.random_gust_max_speed_m_s = 2.0;
  WindModel wind(config, 0.001, RandomStream(6, 0, "wind"));
  int onsets = 0;
  bool previous = false;
  double peak = 0.0;
  const int steps = 2000000;  // 2000 s
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d value = wind.Update(0.001 * k, 2.0, Eigen::Vector3d::Zero());
    const bool gusting = value.norm() > 0.0;
    if (gusting && !previous) ++onsets;
    previous = gusting;
    peak = std::max(peak, value.norm());
  }
  // Onsets per second of gust-free time (~180 expected; 5 sigma ~ 67).
  const double free_time = 2000.0 - onsets * 1.0;
  EXPECT_NEAR(onsets / free_time, 0.1, 5.0 * std::sqrt(180.0) / 1800.0);
  EXPECT_LE(peak, 2.0);
  EXPECT_GT(peak, 1.5);
}

TEST(WindConfigTest, GivenBadValuesThenValidateNamesThePath) {
  WindConfig config;
  config.mean_speed_m_s = -1.0;
  config.gusts.push_back(GustSpec{1.0, 0.0, {1.0, 0.0, 0.0}});
  config.random_gust_rate_per_s = 5000.0;
  const FieldErrors errors = config.Validate(1000.0);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].path, "mean_speed_m_s");
  EXPECT_EQ(errors[1].path, "gusts/0/duration_s");
  EXPECT_EQ(errors[2].path, "random_gust_rate_per_s");
}

}  // namespace
}  // namespace ridgeline::vehicle
