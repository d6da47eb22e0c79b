#pragma once
/// @file
/// Linear analysis and tuning of the paper's vertical channel (paper
/// eqs. 24-29, section 4.1, Tables 2-3).
///
/// Plant: the collective-thrust increment u acts through the motor lag,
///   G_v(s) = w/u = (K/m) / (s (Tm s + 1)),   G_h(s) = h/u = G_v(s) / s,
/// the paper's 8398.7 / (s (s + 6.5)) and 8398.7 / (s^2 (s + 6.5)) for
/// K = 1542 N, m = 1.2 kg, Tm = 0.153 s.
/// Controllers in standard form Kp (1 + 1/(Ti s) + Td s / (Tf s + 1)) with
/// the derivative acting either on the error (the paper's textbook form) or
/// on the measurement (what Ridgeline flies, see docs/gnc.md).

#include <string>

#include "core/field_error.h"
#include "gnc/pid_controller.h"
#include "gnc/transfer_function.h"

namespace ridgeline::gnc {

/// Parameters of G_v, G_h. Defaults: the paper's Table 4.
struct VerticalPlantParameters {
  double thrust_gain_n = 1542.0;         ///< K: thrust per unit u [N].
  double mass_kg = 1.2;                  ///< m used by the transfer functions [kg].
  double motor_time_constant_s = 0.153;  ///< Tm [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("thrust_gain_n", thrust_gain_n);
    visitor.Optional("mass_kg", mass_kg);
    visitor.Optional("motor_time_constant_s", motor_time_constant_s);
  }
  FieldErrors Validate() const;

  /// G_v(s) = (K/m) / (s (Tm s + 1)), vertical velocity per unit u.
  TransferFunction VelocityPlant() const;
  /// G_h(s) = (K/m) / (s^2 (Tm s + 1)), height per unit u.
  TransferFunction HeightPlant() const;
};

/// Where the derivative term acts.
enum class DerivativeForm {
  kOnError,        ///< u = Kp (e + I + Td de/dt): zeros of the PID in the closed loop.
  kOnMeasurement,  ///< u = Kp (e + I - Td dy/dt): no zeros from D (Ridgeline's flight code).
};

/// Parses "error" / "measurement". @throws std::invalid_argument otherwise.
DerivativeForm ParseDerivativeForm(const std::string& text);
const char* DerivativeFormName(DerivativeForm form);

/// Forward C(s) and feedback D(s) of u = C (r - y) - D y for a PID.
/// `derivative_filter_s` Tf >= 0 (0: ideal derivative).
void PidTransferFunctions(const PidGains& gains, DerivativeForm form, double derivative_filter_s,
                          TransferFunction* forward, TransferFunction* feedback);

/// h/r of the paper's single-loop PID on G_h.
TransferFunction SingleLoopClosedLoop(const VerticalPlantParameters& plant, const PidGains& gains, DerivativeForm form,
                                      double derivative_filter_s = 0.0);
/// w/w_set of the cascade's inner loop on G_v.
TransferFunction CascadeInnerClosedLoop(const VerticalPlantParameters& plant, const PidGains& inner,
                                        DerivativeForm form, double derivative_filter_s = 0.0);
/// h/r of the cascade: outer PID on (inner closed loop) / s.
TransferFunction CascadeClosedLoop(const VerticalPlantParameters& plant, const PidGains& inner, const PidGains& outer,
                                   DerivativeForm form, double derivative_filter_s = 0.0);

/// Loop a tuning method acts on.
enum class TuningLoop {
  kSingle,  ///< Single-loop PID on G_h.
  kInner,   ///< Cascade inner loop on G_v.
  kOuter,   ///< Cascade outer loop on (closed inner loop) / s.
};
/// Parses "single" / "inner" / "outer". @throws std::invalid_argument otherwise.
TuningLoop ParseTuningLoop(const std::string& text);

/// The plant seen by the loop being tuned (`inner` and `form` only matter
/// for the outer loop).
TransferFunction TuningPlant(const VerticalPlantParameters& plant, TuningLoop loop, const PidGains& inner,
                             DerivativeForm form);

/// Result of the attenuation-curve (decay-ratio) method, paper Table 2.
struct AttenuationTuning {
  bool found = false;  ///< False when no P gain gives the decay ratio.
  std::string reason;  ///< Why not, when !found.
  double target_decay_ratio = 0.25;
  double proportional_gain = 0.0;  ///< K_s = 1 / delta_s giving the decay ratio.
  double decay_ratio = 0.0;        ///< Decay ratio of the P-only loop at K_s.
  double period_s = 0.0;           ///< T_s: time between the first two peaks [s].
  double first_peak_time_s = 0.0;  ///< t_r: time to the first peak [s] (textbook 10:1 rule's rise time).
  PidGains p;                      ///< delta = delta_s.
  PidGains pi;                     ///< delta = 1.2 delta_s, Ti = 0.5 T_s.
  PidGains pid;                    ///< delta = 0.8 delta_s, Ti = 0.3 T_s, Td = 0.1 T_s.
  PidGains pi_from_rise;           ///< Ti = 2 t_r.
  PidGains pid_from_rise;          ///< Ti = 1.2 t_r, Td = 0.4 t_r.
};

/// Lowers the proportional band (raises K) of the P-only loop around
/// `plant` until successive peaks of its step response decay by
/// `target_decay_ratio` (bisection on log K to 1e-6 relative), then applies
/// Table 2.
AttenuationTuning TuneByAttenuation(const TransferFunction& plant, double target_decay_ratio = 0.25);

/// Fills `tuning`'s K_s, T_s, t_r and the Table 2 gains from a measured P-only
/// experiment (delta = 1/K): P delta_s; PI 1.2 delta_s, Ti 0.5 T_s (or 2 t_r);
/// PID 0.8 delta_s, Ti 0.3 T_s (or 1.2 t_r), Td 0.1 T_s (or 0.4 t_r). Sets found.
void ApplyAttenuationRules(double proportional_gain, double decay_ratio, double period_s, double first_peak_time_s,
                           AttenuationTuning* tuning);

/// Result of the Ziegler-Nichols ultimate-sensitivity method.
struct ZieglerNicholsTuning {
  bool found = false;
  std::string reason;
  double ultimate_gain = 0.0;      ///< K_u: P gain at which the loop is marginally stable.
  double ultimate_period_s = 0.0;  ///< T_u = 2 pi / omega of the imaginary-axis pair [s].
  PidGains p;                      ///< 0.5 K_u.
  PidGains pi;                     ///< 0.45 K_u, Ti = T_u / 1.2.
  PidGains pid;                    ///< 0.6 K_u, Ti = 0.5 T_u, Td = 0.125 T_u.
};

/// Finds K_u by bisection on the largest real part of the P-only
/// closed-loop poles, then applies the classic Ziegler-Nichols table.
ZieglerNicholsTuning TuneByZieglerNichols(const TransferFunction& plant);

/// Fills `tuning` from K_u and T_u [s] with the classic Ziegler-Nichols table
/// (P 0.5 K_u; PI 0.45 K_u, Ti T_u / 1.2; PID 0.6 K_u, Ti T_u / 2, Td T_u / 8). Sets found.
void ApplyZieglerNicholsRules(double ultimate_gain, double ultimate_period_s, ZieglerNicholsTuning* tuning);

}  // namespace ridgeline::gnc
