#pragma once
/// @file
/// Baseline estimator `raw_range`: the tilt-corrected rangefinder alone, as
/// the paper's flight code resembles.
///
///   h = range cos(tilt) (latest valid sample; held through invalid ones),
///   w = first-order low-pass (cut-off f_w) of the range differential,
///   a = first-order low-pass (cut-off f_a) of the differential of w.
/// No gate, no accelerometer: a glitch or a box edge goes straight into h
/// and w. Invalid samples (dropouts) hold the last h and set w to 0.
///
/// Optional glitch handling as ArduPilot's surface tracking
/// (glitch_threshold_m > 0): a tilt-corrected reading that differs from the
/// previous accepted one by glitch_threshold_m or more is a glitch and is
/// dropped, until glitch_samples such readings of the same sign in a row are
/// accepted as a new surface; then the tracked surface is reset, i.e. an
/// offset keeps h continuous (h = range cos(tilt) + offset), so the vehicle
/// keeps its altitude over the new surface instead of following the step.

#include "core/field_error.h"
#include "gnc/state_estimator.h"

namespace ridgeline::gnc {

struct RawRangeConfig {
  double velocity_filter_cutoff_hz = 5.0;      ///< f_w [Hz].
  double acceleration_filter_cutoff_hz = 5.0;  ///< f_a [Hz].
  double glitch_threshold_m = 0.0;             ///< Jump that is a glitch (0: no glitch handling; ArduPilot: 2 m) [m].
  int glitch_samples = 3;  ///< Same-sign glitches in a row accepted as a new surface (ArduPilot: 3) [-].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("velocity_filter_cutoff_hz", velocity_filter_cutoff_hz);
    visitor.Optional("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz);
    visitor.OptionalOmittedAtDefault("glitch_threshold_m", glitch_threshold_m, 0.0);
    visitor.OptionalOmittedAtDefault("glitch_samples", glitch_samples, 3);
  }
  FieldErrors Validate() const;
};

class RawRangeEstimator final : public StateEstimator {
 public:
  explicit RawRangeEstimator(const RawRangeConfig& config);
  void Predict(const vehicle::ImuSample&, double) override {}
  void FuseRange(const vehicle::RangeSample& range, double cos_tilt) override;
  const HeightEstimate& estimate() const override { return estimate_; }
  const EstimatorStatus& status() const override { return status_; }
  std::string name() const override { return "raw_range"; }

 private:
  RawRangeConfig config_;
  HeightEstimate estimate_;
  EstimatorStatus status_;
  bool has_previous_ = false;
  double previous_height_m_ = 0.0;
  double previous_time_s_ = 0.0;
  bool has_reference_ = false;       ///< A reading has been accepted (glitch handling).
  double reference_height_m_ = 0.0;  ///< Last accepted tilt-corrected reading [m].
  double surface_offset_m_ = 0.0;    ///< Added to the reading after an accepted surface reset [m].
  int glitch_count_ = 0;             ///< Signed count of same-sign glitches in a row.
};

}  // namespace ridgeline::gnc
