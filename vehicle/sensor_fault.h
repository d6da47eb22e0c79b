#pragma once
/// @file
/// When an intermittent sensor fault is active: a seeded random onset rate
/// with a fixed duration, and/or a schedule of windows.

#include <array>
#include <string>
#include <vector>

#include "core/field_error.h"
#include "core/random_stream.h"

namespace ridgeline::vehicle {

/// A fault's timing. Random onsets form a Bernoulli process per sample with
/// probability rate_per_s / sample_rate while the fault is inactive (so
/// rate_per_s is the onset rate per second of fault-free time); each onset
/// lasts duration_s (0 = that one sample). The fault is also active inside
/// every scheduled window [start, end]. Default: never.
struct FaultSchedule {
  double rate_per_s = 0.0;                       ///< Random onsets per second of fault-free time [1/s].
  double duration_s = 0.0;                       ///< Length of each random episode; 0 = a single sample [s].
  std::vector<std::array<double, 2>> windows_s;  ///< Scheduled [start, end] windows, flight time [s].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("rate_per_s", rate_per_s);
    visitor.Optional("duration_s", duration_s);
    visitor.Optional("windows_s", windows_s);
  }
  /// `sample_rate_hz` bounds the onset rate (at most one onset per sample).
  FieldErrors Validate(double sample_rate_hz) const;
  bool Enabled() const { return rate_per_s > 0.0 || !windows_s.empty(); }
};

/// State of one fault of one sensor; draws one uniform per sample whatever
/// its state, so the stream's position depends only on the sample count.
class FaultProcess {
 public:
  FaultProcess(const FaultSchedule& schedule, double sample_rate_hz, RandomStream stream);
  /// Advances to the sample at `time_s`; true when the fault acts on it.
  /// `onset` (optional) is set true when a random episode starts at this sample.
  bool Active(double time_s, bool* onset = nullptr);

 private:
  FaultSchedule schedule_;
  double onset_probability_;
  RandomStream stream_;
  double episode_end_s_ = -1.0;
};

}  // namespace ridgeline::vehicle
