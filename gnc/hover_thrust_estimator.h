#pragma once
/// @file
/// One-state Kalman filter of the hover thrust (PX4 mc_hover_thrust_estimator
/// style, field-notes.md): the collective thrust that balances gravity.
///
/// Measurement model, world up: a_up = g (T cos(tilt) / T_h - 1), with T the
/// commanded collective thrust and a_up the measured vertical acceleration;
/// H = da_up/dT_h = -g T cos(tilt) / T_h^2. State random walk with density
/// q_h; innovations past `innovation_gate_sigma` are not fused.

#include "world/field_error.h"

namespace ridgeline::gnc {

struct HoverThrustEstimatorConfig {
  /// Random-walk density of T_h relative to m g [1/sqrt(s)] (PX4 HTE_HT_NOISE 0.0036).
  double process_noise_per_sqrt_s = 0.0036;
  /// Vertical-acceleration measurement noise [m/s^2] (covers motor-lag transients).
  double acceleration_noise_m_s2 = 1.0;
  double innovation_gate_sigma = 3.0;      ///< Gate on |innovation| / sqrt(S) (PX4 HTE_ACC_GATE 3).
  double initial_std_fraction = 0.1;       ///< sqrt(P0) relative to the initial T_h [-].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("process_noise_per_sqrt_s", process_noise_per_sqrt_s);
    visitor.Optional("acceleration_noise_m_s2", acceleration_noise_m_s2);
    visitor.Optional("innovation_gate_sigma", innovation_gate_sigma);
    visitor.Optional("initial_std_fraction", initial_std_fraction);
  }
  FieldErrors Validate() const;
};

class HoverThrustEstimator {
 public:
  /// Starts at `initial_hover_thrust_n` (e.g. the nominal m g) [N].
  HoverThrustEstimator(const HoverThrustEstimatorConfig& config, double initial_hover_thrust_n,
                       double gravity_m_s2);
  /// One step: `thrust_n` commanded collective thrust, `cos_tilt`,
  /// `vertical_acceleration_m_s2` measured (world up, gravity removed), `dt_s`.
  void Update(double thrust_n, double cos_tilt, double vertical_acceleration_m_s2, double dt_s);

  double hover_thrust_n() const { return hover_thrust_n_; }
  double variance() const { return variance_; }
  long rejected_count() const { return rejected_count_; }

 private:
  HoverThrustEstimatorConfig config_;
  double nominal_n_;
  double gravity_m_s2_;
  double hover_thrust_n_;  ///< T_h estimate [N].
  double variance_;        ///< Its variance [N^2].
  long rejected_count_ = 0;
};

}  // namespace ridgeline::gnc
