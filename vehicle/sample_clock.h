#pragma once
/// @file
/// Fixed-rate sampling schedule of a sensor inside the fixed-step physics loop.

#include <cstdint>

namespace ridgeline::vehicle {

/// Tells when a sensor of rate f samples. Sample k is due at the first
/// physics step whose time is >= k / f (a sensor slower than the physics
/// rate that does not divide it samples with up to one step of jitter).
class SampleClock {
 public:
  /// `rate_hz` > 0.
  explicit SampleClock(double rate_hz) : period_s_(1.0 / rate_hz) {}

  /// True (and advances to the next sample) when a sample is due at `time_s`.
  bool Due(double time_s) {
    // Tolerance of a nanosecond absorbs rounding of accumulated step times.
    if (time_s + 1e-9 < static_cast<double>(next_index_) * period_s_) return false;
    ++next_index_;
    while (static_cast<double>(next_index_) * period_s_ <= time_s + 1e-9) ++next_index_;
    return true;
  }

  double period_s() const { return period_s_; }

 private:
  double period_s_;
  std::uint64_t next_index_ = 0;
};

}  // namespace ridgeline::vehicle
