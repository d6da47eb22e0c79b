#include "vehicle/wind_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "vehicle/gauss_markov.h"

namespace ridgeline::vehicle {
namespace {

constexpr double kFoot = 0.3048;

/// The height the low-altitude form is evaluated at [ft]: clamped to
/// [turbulence_min_height_m, 1000 ft].
double DrydenHeightFt(const WindConfig& config, double height_m) {
  return std::clamp(height_m, config.turbulence_min_height_m, 1000.0 * kFoot) / kFoot;
}

}  // namespace

FieldErrors GustSpec::Validate() const {
  FieldErrors errors;
  RequireNonNegative("start_s", start_s, &errors);
  RequirePositive("duration_s", duration_s, &errors);
  for (int axis = 0; axis < 3; ++axis) {
    RequireInRange("amplitude_m_s/" + std::to_string(axis), amplitude_m_s[static_cast<std::size_t>(axis)], -50.0, 50.0,
                   &errors);
  }
  return errors;
}

FieldErrors WindConfig::Validate(double physics_rate_hz) const {
  FieldErrors errors;
  RequireInRange("mean_speed_m_s", mean_speed_m_s, 0.0, 50.0, &errors);
  RequireInRange("mean_direction_deg", mean_direction_deg, -360.0, 360.0, &errors);
  RequireInRange("turbulence_w20_m_s", turbulence_w20_m_s, 0.0, 50.0, &errors);
  RequireInRange("turbulence_min_height_m", turbulence_min_height_m, 0.1, 300.0, &errors);
  RequirePositive("turbulence_min_airspeed_m_s", turbulence_min_airspeed_m_s, &errors);
  RequireWithinLimit("gusts", "gives gusts:", static_cast<double>(gusts.size()), limits::kMaxGusts, "kMaxGusts",
                     &errors);
  if (gusts.size() > static_cast<std::size_t>(limits::kMaxGusts)) return errors;
  for (std::size_t i = 0; i < gusts.size(); ++i)
    AppendNested("gusts/" + std::to_string(i), gusts[i].Validate(), &errors);
  RequireInRange("random_gust_rate_per_s", random_gust_rate_per_s, 0.0, physics_rate_hz, &errors);
  RequireInRange("random_gust_max_speed_m_s", random_gust_max_speed_m_s, 0.0, 50.0, &errors);
  RequirePositive("random_gust_duration_s", random_gust_duration_s, &errors);
  return errors;
}

DrydenParameters LowAltitudeDryden(const WindConfig& config, double height_m) {
  const double h_ft = DrydenHeightFt(config, height_m);
  const double denominator = 0.177 + 0.000823 * h_ft;
  DrydenParameters parameters;
  parameters.sigma_w_m_s = 0.1 * config.turbulence_w20_m_s;
  parameters.sigma_u_m_s = parameters.sigma_w_m_s / std::pow(denominator, 0.4);
  parameters.sigma_v_m_s = parameters.sigma_u_m_s;
  parameters.length_w_m = h_ft * kFoot;
  parameters.length_u_m = h_ft / std::pow(denominator, 1.2) * kFoot;
  parameters.length_v_m = parameters.length_u_m;
  return parameters;
}

double DrydenSpectrum(const DrydenParameters& p, int channel, double airspeed_m_s, double omega_rad_s) {
  if (channel == 0) {
    const double x = p.length_u_m * omega_rad_s / airspeed_m_s;
    return p.sigma_u_m_s * p.sigma_u_m_s * 2.0 * p.length_u_m / (std::numbers::pi * airspeed_m_s) / (1.0 + x * x);
  }
  const double sigma = channel == 1 ? p.sigma_v_m_s : p.sigma_w_m_s;
  const double length = channel == 1 ? p.length_v_m : p.length_w_m;
  const double x = length * omega_rad_s / airspeed_m_s;
  return sigma * sigma * length / (std::numbers::pi * airspeed_m_s) * (1.0 + 3.0 * x * x) /
         ((1.0 + x * x) * (1.0 + x * x));
}

Eigen::Vector3d OneMinusCosineGust(const GustSpec& gust, double time_s) {
  if (time_s < gust.start_s || time_s > gust.start_s + gust.duration_s) return Eigen::Vector3d::Zero();
  const double shape = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (time_s - gust.start_s) / gust.duration_s));
  return shape * Eigen::Vector3d(gust.amplitude_m_s[0], gust.amplitude_m_s[1], gust.amplitude_m_s[2]);
}

WindModel::WindModel(const WindConfig& config, double time_step_s, RandomStream stream)
    : config_(config), dt_s_(time_step_s), stream_(stream), gust_stream_(DeriveStream(stream, "gusts")) {
  const double direction = config.mean_direction_deg * std::numbers::pi / 180.0;
  u_axis_ = Eigen::Vector3d(std::cos(direction), std::sin(direction), 0.0);
  v_axis_ = Eigen::Vector3d(-std::sin(direction), std::cos(direction), 0.0);
  mean_ = config.mean_speed_m_s * u_axis_;
  if (config.turbulence_w20_m_s > 0.0) {
    // Start the filters in their stationary distribution (unit variance states).
    u_ = stream_.Normal();
    for (int c = 0; c < 2; ++c) {
      x1_[static_cast<std::size_t>(c)] = stream_.Normal();
      x2_[static_cast<std::size_t>(c)] = x1_[static_cast<std::size_t>(c)];
    }
  }
}

Eigen::Vector3d WindModel::ScheduledGust(double time_s) const {
  Eigen::Vector3d gust = Eigen::Vector3d::Zero();
  for (const GustSpec& spec : config_.gusts) gust += OneMinusCosineGust(spec, time_s);
  return gust;
}

Eigen::Vector3d WindModel::Update(double time_s, double height_m, const Eigen::Vector3d& vehicle_velocity_m_s) {
  Eigen::Vector3d wind = mean_;
  if (config_.turbulence_w20_m_s > 0.0) {
    // The parameters depend on the height only through the clamped height,
    // which stays at its floor while the vehicle flies below it.
    const double h_ft = DrydenHeightFt(config_, height_m);
    if (!(h_ft == dryden_height_ft_)) {
      dryden_ = LowAltitudeDryden(config_, height_m);
      dryden_height_ft_ = h_ft;
    }
    const DrydenParameters& p = dryden_;
    const double airspeed = std::max((vehicle_velocity_m_s - mean_).norm(), config_.turbulence_min_airspeed_m_s);
    // u: exact Gauss-Markov with correlation time L_u / V, unit variance.
    const double a_u = std::exp(-dt_s_ * airspeed / p.length_u_m);
    const double b_u = std::sqrt(1.0 - a_u * a_u);
    u_ = a_u * u_ + b_u * stream_.Normal();
    const double lengths[2] = {p.length_v_m, p.length_w_m};
    const double sigmas[2] = {p.sigma_v_m_s, p.sigma_w_m_s};
    double out[2];
    for (std::size_t c = 0; c < 2; ++c) {
      // L_v = L_u in the low-altitude model: the same factors, not computed twice.
      const bool same_as_u = lengths[c] == p.length_u_m;
      const double a = same_as_u ? a_u : std::exp(-dt_s_ * airspeed / lengths[c]);
      const double b = same_as_u ? b_u : std::sqrt(1.0 - a * a);
      x2_[c] = a * x2_[c] + (1.0 - a) * x1_[c];
      x1_[c] = a * x1_[c] + b * stream_.Normal();
      out[c] = sigmas[c] / std::numbers::sqrt2 * (std::numbers::sqrt3 * x1_[c] + (1.0 - std::numbers::sqrt3) * x2_[c]);
    }
    turbulence_ = Eigen::Vector3d(p.sigma_u_m_s * u_, out[0], out[1]);
    wind += turbulence_.x() * u_axis_ + turbulence_.y() * v_axis_ + Eigen::Vector3d(0.0, 0.0, turbulence_.z());
  }
  if (!config_.gusts.empty()) wind += ScheduledGust(time_s);
  if (config_.random_gust_rate_per_s > 0.0) {
    // Three draws every step whatever the state: the stream position depends only on time.
    const double onset = gust_stream_.Uniform();
    const double speed = gust_stream_.Uniform(0.0, config_.random_gust_max_speed_m_s);
    const double heading = gust_stream_.Uniform(0.0, 2.0 * std::numbers::pi);
    const bool in_gust = random_gust_start_s_ >= 0.0 && time_s <= random_gust_start_s_ + config_.random_gust_duration_s;
    if (!in_gust && onset < config_.random_gust_rate_per_s * dt_s_) {
      random_gust_start_s_ = time_s;
      random_gust_amplitude_ = speed * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
    }
    if (random_gust_start_s_ >= 0.0) {
      GustSpec gust;
      gust.start_s = random_gust_start_s_;
      gust.duration_s = config_.random_gust_duration_s;
      gust.amplitude_m_s = {random_gust_amplitude_.x(), random_gust_amplitude_.y(), 0.0};
      wind += OneMinusCosineGust(gust, time_s);
    }
  }
  return wind;
}

}  // namespace ridgeline::vehicle
