#pragma once
/// @file
/// Scalar first-order Gauss-Markov process (and its random-walk limit), and
/// derivation of independent sub-streams from a sensor's stream.

#include <cmath>
#include <string_view>

#include "core/content_hash.h"
#include "core/random_stream.h"

namespace ridgeline::vehicle {

/// Independent stream for one error source of a sensor, derived from the
/// sensor's own stream without advancing it (so enabling a new error source
/// leaves the other draws of that sensor unchanged).
inline RandomStream DeriveStream(const RandomStream& parent, std::string_view name) {
  RandomStream copy = parent;
  return RandomStream(copy.NextU64() ^ Fnv1a64Hash(name));
}

/// Exact discretisation of db/dt = -b / tau + sqrt(2 sigma^2 / tau) w(t)
/// (stationary standard deviation sigma, correlation time tau) over a step
/// dt: b_{k+1} = a b_k + sigma sqrt(1 - a^2) n_k, a = exp(-dt / tau),
/// n_k ~ N(0, 1). With tau = 0 it is the random walk db/dt = K w(t) of
/// intensity K (b_{k+1} = b_k + K sqrt(dt) n_k).
class GaussMarkov {
 public:
  GaussMarkov() = default;
  /// Random walk of intensity `random_walk` [unit/sqrt(s)] when
  /// `correlation_time_s` = 0; otherwise a Gauss-Markov process whose short-term
  /// random walk has that intensity (sigma = K sqrt(tau / 2)). Step `dt_s` > 0.
  static GaussMarkov FromRandomWalk(double random_walk, double correlation_time_s, double dt_s) {
    GaussMarkov process;
    if (correlation_time_s <= 0.0) {
      process.decay_ = 1.0;
      process.drive_ = random_walk * std::sqrt(dt_s);
    } else {
      process.decay_ = std::exp(-dt_s / correlation_time_s);
      const double sigma = random_walk * std::sqrt(0.5 * correlation_time_s);
      process.drive_ = sigma * std::sqrt(1.0 - process.decay_ * process.decay_);
    }
    return process;
  }
  /// Stationary process of standard deviation `sigma` and correlation time
  /// `correlation_time_s` > 0, sampled every `dt_s`.
  static GaussMarkov FromStationary(double sigma, double correlation_time_s, double dt_s) {
    GaussMarkov process;
    process.decay_ = std::exp(-dt_s / correlation_time_s);
    process.drive_ = sigma * std::sqrt(1.0 - process.decay_ * process.decay_);
    return process;
  }

  /// Advances one step with the standard normal draw `normal`; returns the new value.
  double Advance(double normal) {
    value_ = decay_ * value_ + drive_ * normal;
    return value_;
  }
  double value() const { return value_; }
  void set_value(double value) { value_ = value; }
  bool active() const { return drive_ != 0.0 || value_ != 0.0; }

 private:
  double decay_ = 1.0;
  double drive_ = 0.0;
  double value_ = 0.0;
};

}  // namespace ridgeline::vehicle
