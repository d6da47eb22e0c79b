#pragma once
/// @file
/// Barometric altimeter (MS5611 class), white noise only in this version.

#include "vehicle/sample_clock.h"
#include "vehicle/vehicle_state.h"
#include "world/field_error.h"
#include "world/random_stream.h"

namespace ridgeline::vehicle {

/// Defaults from the field notes: 50 Hz, about 1 Pa RMS (about 8 cm).
struct BarometerConfig {
  double rate_hz = 50.0;       ///< Sample rate [Hz].
  double noise_std_m = 0.08;   ///< White altitude noise, 1 sigma [m].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_hz", rate_hz);
    visitor.Optional("noise_std_m", noise_std_m);
  }
  FieldErrors Validate(double physics_rate_hz) const;
};

/// One barometer output.
struct BarometerSample {
  double time_s = 0.0;      ///< Sample time [s].
  double altitude_m = 0.0;  ///< Pressure altitude, world z plus noise [m].
};

class Barometer {
 public:
  Barometer(const BarometerConfig& config, RandomStream noise);
  bool Due(double time_s) { return clock_.Due(time_s); }
  BarometerSample Sample(const VehicleState& state);

 private:
  BarometerConfig config_;
  RandomStream noise_;
  SampleClock clock_;
};

}  // namespace ridgeline::vehicle
