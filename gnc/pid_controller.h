#pragma once
/// @file
/// PID in standard (ISA) form with derivative on measurement and anti-windup.

#include "core/field_error.h"

namespace ridgeline::gnc {

/// Gains of u = Kp (e + (1/Ti) integral(e) dt + Td d(e)/dt), the form the
/// paper's attenuation-curve table produces (Kp = 1/delta).
struct PidGains {
  double kp = 0.0;    ///< Proportional gain Kp [output units per error unit].
  double ti_s = 0.0;  ///< Integral time Ti [s]; 0 disables the integral term.
  double td_s = 0.0;  ///< Derivative time Td (the paper's tau) [s]; 0 disables it.

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("kp", kp);
    visitor.Required("ti_s", ti_s);
    visitor.Required("td_s", td_s);
  }
  FieldErrors Validate() const;
};

/// Discrete PID: the integral is a forward-Euler sum; the derivative acts on
/// the measurement, not the error, so a setpoint step or a terrain step in
/// the error produces no kick; the caller supplies the measurement's rate
/// (already filtered, e.g. an estimator's velocity), so no raw noise is
/// differentiated here.
///
/// Anti-windup by conditional integration: the integrator does not move
/// while the output is saturated and the error would drive it further into
/// saturation, and the output is clamped to [output_min, output_max].
class PidController {
 public:
  PidController(const PidGains& gains, double output_min, double output_max);

  /// One update. `error` = setpoint - measurement; `measurement_rate` =
  /// d(measurement)/dt; `dt_s` > 0. Returns the clamped output.
  double Update(double error, double measurement_rate, double dt_s);

  /// Sets the integral state to produce `integral_output` from the I term.
  void ResetIntegral(double integral_output = 0.0);

  /// True when the last output was clamped.
  bool saturated() const { return saturated_; }
  /// Contribution of the integral term to the last output.
  double integral_output() const;

 private:
  PidGains gains_;
  double output_min_;
  double output_max_;
  double integral_ = 0.0;  ///< Integral of the error [error unit * s].
  bool saturated_ = false;
};

}  // namespace ridgeline::gnc
