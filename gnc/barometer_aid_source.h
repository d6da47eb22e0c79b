#pragma once
/// @file
/// Barometer aid source of `nav_ekf`: the height reference (as EKF2's
/// default). Update: innovation altitude - p_z, H = dp_z, R = sigma_b^2.
/// Fuse: innovation gate. Reset: the first sample sets the altitude when
/// nothing else has (p_z and t shifted together, the clearance unchanged).

#include "core/field_error.h"
#include "gnc/navigation_filter_core.h"
#include "vehicle/barometer.h"

namespace ridgeline::gnc {

struct BarometerAidConfig {
  double barometer_noise_std_m = 0.08;  ///< sigma_b (MS5611 class, 1 Pa) [m].
  double barometer_gate_sigma = 5.0;    ///< (PX4 EKF2_BARO_GATE 5) [sigma].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("barometer_noise_std_m", barometer_noise_std_m);
    visitor.Optional("barometer_gate_sigma", barometer_gate_sigma);
  }
  /// Errors keyed by the field names above.
  FieldErrors Validate() const;
};

class BarometerAidSource {
 public:
  explicit BarometerAidSource(const BarometerAidConfig& config) : config_(config) {}

  /// One sample: Reset when the altitude is not yet known, then Update and Fuse; publishes into `status`.
  void Control(const vehicle::BarometerSample& sample, NavigationFilterCore* core, AidSourceStatus* status) const;
  ScalarObservation Update(const vehicle::BarometerSample& sample, const NavigationFilterCore& core) const;
  /// Gated scalar fusion of `observation`; true when fused.
  bool Fuse(const ScalarObservation& observation, NavigationFilterCore* core, AidSourceStatus* status) const;
  /// p_z <- altitude, t shifted by the same amount; marks the altitude known.
  static void Reset(const vehicle::BarometerSample& sample, NavigationFilterCore* core);

 private:
  BarometerAidConfig config_;
};

}  // namespace ridgeline::gnc
