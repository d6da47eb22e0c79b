#pragma once
/// @file
/// Barometric altimeter (MS5611 class): white noise, slow drift, ground-effect
/// error near the ground, latency.
///
///   altitude_k = z_k + n_k + d_k + e_ge(h_k)
/// with n white (sigma noise_std_m), d a Gauss-Markov drift (stationary sigma
/// drift_std_m, correlation time drift_time_constant_s: temperature drift),
/// and the ground-effect error e_ge(h) = ground_effect_error_m (1 - h / H)
/// for height above ground h < H = ground_effect_height_m, else 0 (prop wash
/// raises the static pressure under a low vehicle; negative = reads low).

#include "core/field_error.h"
#include "core/random_stream.h"
#include "vehicle/gauss_markov.h"
#include "vehicle/sample_clock.h"
#include "vehicle/vehicle_state.h"

namespace ridgeline::vehicle {

/// Defaults of an MS5611-class part as PX4 SITL models it: 50 Hz, about 1 Pa
/// RMS (about 8 cm); the
/// ground-effect band is the autopilots' 0.5 m. Drift and ground-effect
/// magnitude default to 0 (off): no published figure to default to.
struct BarometerConfig {
  double rate_hz = 50.0;                 ///< Sample rate [Hz].
  double noise_std_m = 0.08;             ///< White altitude noise, 1 sigma [m].
  double drift_std_m = 0.0;              ///< Stationary 1 sigma of the slow drift [m] (0 = off).
  double drift_time_constant_s = 600.0;  ///< Correlation time of the drift [s].
  double ground_effect_height_m = 0.5;   ///< Height above ground below which ground effect acts [m].
  double ground_effect_error_m = 0.0;    ///< Altitude error at touchdown, ramping to 0 at the band top [m].
  double latency_s = 0.0;                ///< Delay from measurement to delivery [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("noise_std_m", noise_std_m);
    visitor.Optional("drift_std_m", drift_std_m);
    visitor.Optional("drift_time_constant_s", drift_time_constant_s);
    visitor.Optional("ground_effect_height_m", ground_effect_height_m);
    visitor.Optional("ground_effect_error_m", ground_effect_error_m);
    visitor.Optional("latency_s", latency_s);
  }
  FieldErrors Validate(double physics_rate_hz) const;
};

/// One barometer output.
struct BarometerSample {
  double time_s = 0.0;      ///< Sample time [s].
  double altitude_m = 0.0;  ///< Pressure altitude, world z plus noise [m].
};

/// White noise from the stream passed in (one draw per sample, as before);
/// the drift draws from a stream derived from it.
class Barometer {
 public:
  Barometer(const BarometerConfig& config, RandomStream noise);
  bool Due(double time_s) { return clock_.Due(time_s); }
  /// Measures far from the ground (no ground effect).
  BarometerSample Sample(const VehicleState& state);
  /// Measures with `height_above_ground_m` [m] driving the ground-effect error.
  BarometerSample Sample(const VehicleState& state, double height_above_ground_m);
  const BarometerConfig& config() const { return config_; }

 private:
  BarometerConfig config_;
  RandomStream noise_;
  RandomStream drift_noise_;
  SampleClock clock_;
  GaussMarkov drift_;
};

}  // namespace ridgeline::vehicle
