#pragma once
/// @file
/// GNSS receiver: position and velocity fixes with white noise, a
/// Gauss-Markov position bias, outage windows and a fixed latency.
///
///   p_fix(t_m) = p(t_m) + b(t_m) + n_p,  v_fix(t_m) = v(t_m) + n_v
/// per axis, b first-order Gauss-Markov (stationary sigma, correlation time
/// tau), delivered at t_m + latency (the first physics step at or after it,
/// through a SampleDelay). During an outage the fix is delivered with valid = false.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/field_error.h"
#include "core/random_stream.h"
#include "vehicle/gauss_markov.h"
#include "vehicle/sample_clock.h"
#include "vehicle/vehicle_state.h"

namespace ridgeline::vehicle {

/// One GNSS fix as delivered to the estimator.
struct GnssSample {
  double time_s = 0.0;         ///< Time the fix is delivered (measurement time + latency) [s].
  double measured_at_s = 0.0;  ///< Time the fix describes [s].
  bool valid = false;          ///< False during an outage.
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< Antenna position, world ENU [m].
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< Velocity, world ENU [m/s].
  double horizontal_accuracy_m = 1.0;                      ///< Reported 1-sigma horizontal position accuracy [m].
  double vertical_accuracy_m = 2.0;                        ///< Reported 1-sigma vertical position accuracy [m].
  double speed_accuracy_m_s = 0.3;                         ///< Reported 1-sigma velocity accuracy [m/s].
};

/// Consumer receiver defaults: 5 Hz, 120 ms delay, horizontal
/// accuracy about 1 m split into 0.3 m white noise and a 0.95 m Gauss-Markov
/// bias (tau 60 s), vertical twice that, velocity noise 0.3 m/s. Outages off.
struct GnssConfig {
  double rate_hz = 5.0;                   ///< Fix rate [Hz].
  double latency_s = 0.12;                ///< Delay from measurement to delivery [s].
  double horizontal_noise_std_m = 0.3;    ///< White position noise per horizontal axis, 1 sigma [m].
  double vertical_noise_std_m = 0.6;      ///< White position noise, vertical, 1 sigma [m].
  double horizontal_bias_std_m = 0.95;    ///< Gauss-Markov bias per horizontal axis, stationary 1 sigma [m].
  double vertical_bias_std_m = 1.9;       ///< Gauss-Markov bias, vertical, stationary 1 sigma [m].
  double bias_correlation_time_s = 60.0;  ///< Bias correlation time tau [s].
  double velocity_noise_std_m_s = 0.3;    ///< White velocity noise per axis, 1 sigma [m/s].
  /// Scheduled outages [start, end] in flight time [s]: fixes measured inside are invalid.
  std::vector<std::array<double, 2>> outage_windows_s;
  double outage_rate_per_s = 0.0;  ///< Random outage onsets per second of fix time [1/s].
  double outage_duration_s = 5.0;  ///< Length of a random outage [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("latency_s", latency_s);
    visitor.Optional("horizontal_noise_std_m", horizontal_noise_std_m);
    visitor.Optional("vertical_noise_std_m", vertical_noise_std_m);
    visitor.Optional("horizontal_bias_std_m", horizontal_bias_std_m);
    visitor.Optional("vertical_bias_std_m", vertical_bias_std_m);
    visitor.Optional("bias_correlation_time_s", bias_correlation_time_s);
    visitor.Optional("velocity_noise_std_m_s", velocity_noise_std_m_s);
    visitor.Optional("outage_windows_s", outage_windows_s);
    visitor.Optional("outage_rate_per_s", outage_rate_per_s);
    visitor.Optional("outage_duration_s", outage_duration_s);
  }
  FieldErrors Validate(double physics_rate_hz) const;
};

/// Measures fixes at its rate; Measure() returns the fix stamped with its
/// delivery time, the caller holds it in a SampleDelay (see FlyFlight).
class Gnss {
 public:
  Gnss(const GnssConfig& config, RandomStream noise);
  bool Due(double time_s) { return clock_.Due(time_s); }
  /// Fix of `state` measured now (state.time_s), time_s = measured + latency.
  GnssSample Measure(const VehicleState& state);
  const GnssConfig& config() const { return config_; }

 private:
  bool InOutage(double time_s);

  GnssConfig config_;
  RandomStream noise_;
  RandomStream bias_noise_;
  RandomStream outage_noise_;
  SampleClock clock_;
  std::array<GaussMarkov, 3> bias_;
  double random_outage_end_s_ = -1.0;
};

}  // namespace ridgeline::vehicle
