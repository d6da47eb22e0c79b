#pragma once
/// @file
/// Wind at the vehicle: mean wind, Dryden turbulence (MIL-F-8785C /
/// MIL-HDBK-1797 low-altitude form) and discrete 1-cosine gusts, all seeded.
///
/// Turbulence (h the height above ground in feet, clamped to
/// [min_height, 1000 ft]; W20 the wind speed at 20 ft):
///   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
///   L_w = h,            L_u = L_v = h / (0.177 + 0.000823 h)^1.2
/// with spectra (one-sided in omega [rad/s], integrating to sigma^2; V the
/// airspeed, at least min_airspeed):
///   Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
///   Phi_v(w) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2, same for w.
/// u lies along the mean wind (world +x when there is none), v horizontal to
/// its left, w up. u is an exactly discretised first-order Gauss-Markov
/// process; v and w are the unit-variance first-order process x1 (time
/// constant tau = L / V) passed through (1 + sqrt(3) tau s) / (1 + tau s):
///   y = sigma / sqrt(2) (sqrt(3) x1 + (1 - sqrt(3)) x2),  x2 = x1 low-passed with tau
/// (x2 zero-order-hold discretised: spectral error of order dt / tau).
///
/// Gust (start t0, duration T, amplitude A, world ENU):
///   g(t) = A / 2 (1 - cos(2 pi (t - t0) / T)) for t0 <= t <= t0 + T, else 0.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <vector>

#include "core/field_error.h"
#include "core/random_stream.h"

namespace ridgeline::vehicle {

/// One scheduled 1-cosine gust.
struct GustSpec {
  double start_s = 0.0;                                ///< Gust start, flight time [s].
  double duration_s = 1.0;                             ///< Rise and fall time T [s].
  std::array<double, 3> amplitude_m_s{1.0, 0.0, 0.0};  ///< Peak gust velocity A, world ENU [m/s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("start_s", start_s);
    visitor.Optional("duration_s", duration_s);
    visitor.Optional("amplitude_m_s", amplitude_m_s);
  }
  FieldErrors Validate() const;
};

/// Wind configuration; everything defaults to calm (the paper flew indoors).
struct WindConfig {
  double mean_speed_m_s = 0.0;      ///< Mean horizontal wind speed [m/s].
  double mean_direction_deg = 0.0;  ///< Direction the wind blows toward, from world +x toward +y [deg].
  /// Dryden W20, the wind speed at 20 ft (6.1 m) setting the intensities
  /// (MIL-F-8785C: 15 kn light, 30 kn moderate, 45 kn severe) [m/s]; 0 = no turbulence.
  double turbulence_w20_m_s = 0.0;
  double turbulence_min_height_m = 3.048;    ///< Height floor of the low-altitude form (10 ft) [m].
  double turbulence_min_airspeed_m_s = 1.0;  ///< Airspeed floor V for the time scales L / V [m/s].
  std::vector<GustSpec> gusts;               ///< Scheduled gusts.
  double random_gust_rate_per_s = 0.0;       ///< Random gust onsets per second (Poisson) [1/s].
  double random_gust_max_speed_m_s =
      3.0;                              ///< Random gust peak, uniform in [0, max], random horizontal direction [m/s].
  double random_gust_duration_s = 2.0;  ///< Random gust duration T [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("mean_speed_m_s", mean_speed_m_s);
    visitor.Optional("mean_direction_deg", mean_direction_deg);
    visitor.Optional("turbulence_w20_m_s", turbulence_w20_m_s);
    visitor.Optional("turbulence_min_height_m", turbulence_min_height_m);
    visitor.Optional("turbulence_min_airspeed_m_s", turbulence_min_airspeed_m_s);
    visitor.Optional("gusts", gusts);
    visitor.Optional("random_gust_rate_per_s", random_gust_rate_per_s);
    visitor.Optional("random_gust_max_speed_m_s", random_gust_max_speed_m_s);
    visitor.Optional("random_gust_duration_s", random_gust_duration_s);
  }
  /// `physics_rate_hz` bounds the random gust rate.
  FieldErrors Validate(double physics_rate_hz) const;
  bool Calm() const {
    return mean_speed_m_s == 0.0 && turbulence_w20_m_s == 0.0 && gusts.empty() && random_gust_rate_per_s == 0.0;
  }
};

/// Dryden intensities and scales at one height.
struct DrydenParameters {
  double sigma_u_m_s = 0.0, sigma_v_m_s = 0.0, sigma_w_m_s = 0.0;  ///< Intensities [m/s].
  double length_u_m = 0.0, length_v_m = 0.0, length_w_m = 0.0;     ///< Scale lengths [m].
};

/// MIL-F-8785C low-altitude intensities and scales at `height_m` above ground.
DrydenParameters LowAltitudeDryden(const WindConfig& config, double height_m);

/// Dryden one-sided spectrum [ (m/s)^2 / (rad/s) ] of channel 0 (u), 1 (v) or
/// 2 (w) at angular frequency `omega_rad_s` and airspeed `airspeed_m_s`.
double DrydenSpectrum(const DrydenParameters& parameters, int channel, double airspeed_m_s, double omega_rad_s);

/// Steps the wind once per physics step. Owns its stream; never allocates per step.
class WindModel {
 public:
  WindModel(const WindConfig& config, double time_step_s, RandomStream stream);
  /// Wind at `time_s` [s] for a vehicle `height_m` above ground moving at
  /// `vehicle_velocity_m_s` (world); call once per step, times increasing.
  Eigen::Vector3d Update(double time_s, double height_m, const Eigen::Vector3d& vehicle_velocity_m_s);
  /// Turbulence part of the last Update, in the (u, v, w) wind axes [m/s].
  const Eigen::Vector3d& turbulence_uvw_m_s() const { return turbulence_; }
  /// Gust part at `time_s` (scheduled gusts only) [m/s].
  Eigen::Vector3d ScheduledGust(double time_s) const;

 private:
  WindConfig config_;
  double dt_s_;
  RandomStream stream_;
  RandomStream gust_stream_;
  Eigen::Vector3d mean_;
  Eigen::Vector3d u_axis_, v_axis_;
  // Dryden filter states: u channel, then x1, x2 of the v and w channels.
  double u_ = 0.0;
  std::array<double, 2> x1_{}, x2_{};
  Eigen::Vector3d turbulence_ = Eigen::Vector3d::Zero();
  // LowAltitudeDryden at the clamped height dryden_height_ft_ (NaN: none yet).
  double dryden_height_ft_ = std::numeric_limits<double>::quiet_NaN();
  DrydenParameters dryden_;
  // Random gust in progress.
  double random_gust_start_s_ = -1.0;
  Eigen::Vector3d random_gust_amplitude_ = Eigen::Vector3d::Zero();
};

/// 1-cosine gust shape of `gust` at `time_s`.
Eigen::Vector3d OneMinusCosineGust(const GustSpec& gust, double time_s);

}  // namespace ridgeline::vehicle
