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

#include "core/field_error.h"
#include "gnc/state_estimator.h"

namespace ridgeline::gnc {

struct RawRangeConfig {
  double velocity_filter_cutoff_hz = 5.0;      ///< f_w [Hz].
  double acceleration_filter_cutoff_hz = 5.0;  ///< f_a [Hz].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("velocity_filter_cutoff_hz", velocity_filter_cutoff_hz);
    visitor.Optional("acceleration_filter_cutoff_hz", acceleration_filter_cutoff_hz);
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
};

}  // namespace ridgeline::gnc
