#pragma once
/// @file
/// One-state Kalman filter of the hover thrust (PX4 mc_hover_thrust_estimator
/// style): the collective thrust that balances gravity.
///
/// Measurement model, world up: a_up = g (T cos(tilt) / T_h - 1), with T the
/// thrust the motors make and a_up the measured vertical acceleration;
/// H = da_up/dT_h = -g T cos(tilt) / T_h^2. T is the commanded collective
/// thrust through the motors' first-order lag, T' = (T_cmd - T) / Tm
/// (`thrust_time_constant_s`; 0 = the command itself, as PX4 does for its
/// fast motors): with the paper's Tm = 0.153 s, comparing the raw command
/// with the acceleration turns every thrust step into a false hover-thrust
/// change of several percent (docs/paper-reproduction.md, autopilot). State
/// random walk with density q_h; innovations past `innovation_gate_sigma`
/// and non-finite ones are not fused (counted in rejected_count()).

#include "core/field_error.h"

namespace ridgeline::gnc {

struct HoverThrustEstimatorConfig {
  /// Random-walk density of T_h relative to m g [1/sqrt(s)] (PX4 HTE_HT_NOISE 0.0036).
  double process_noise_per_sqrt_s = 0.0036;
  /// Vertical-acceleration measurement noise [m/s^2] (covers motor-lag transients).
  double acceleration_noise_m_s2 = 1.0;
  double innovation_gate_sigma = 3.0;  ///< Gate on |innovation| / sqrt(S) (PX4 HTE_ACC_GATE 3).
  double initial_std_fraction = 0.1;   ///< sqrt(P0) relative to the initial T_h [-].
  /// Motor lag between the thrust command and the thrust (paper Table 4 Tm);
  /// 0 = use the command as the thrust [s].
  double thrust_time_constant_s = 0.153;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("process_noise_per_sqrt_s", process_noise_per_sqrt_s);
    visitor.Optional("acceleration_noise_m_s2", acceleration_noise_m_s2);
    visitor.Optional("innovation_gate_sigma", innovation_gate_sigma);
    visitor.Optional("initial_std_fraction", initial_std_fraction);
    visitor.Optional("thrust_time_constant_s", thrust_time_constant_s);
  }
  FieldErrors Validate() const;
};

class HoverThrustEstimator {
 public:
  /// Starts at `initial_hover_thrust_n` (e.g. the nominal m g) [N].
  HoverThrustEstimator(const HoverThrustEstimatorConfig& config, double initial_hover_thrust_n, double gravity_m_s2);
  /// One step: `thrust_n` collective thrust commanded over the last `dt_s`,
  /// `cos_tilt`, `vertical_acceleration_m_s2` measured now (world up,
  /// gravity removed).
  void Update(double thrust_n, double cos_tilt, double vertical_acceleration_m_s2, double dt_s);

  double hover_thrust_n() const { return hover_thrust_n_; }
  double variance() const { return variance_; }
  long rejected_count() const { return rejected_count_; }
  /// The modelled motor thrust the last update compared with the acceleration [N].
  double modelled_thrust_n() const { return modelled_thrust_n_; }

 private:
  HoverThrustEstimatorConfig config_;
  double nominal_n_;
  double gravity_m_s2_;
  double hover_thrust_n_;     ///< T_h estimate [N].
  double variance_;           ///< Its variance [N^2].
  double modelled_thrust_n_;  ///< Command through the motor lag [N].
  long rejected_count_ = 0;
};

}  // namespace ridgeline::gnc
