#include "results/flight_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ridgeline::results {

FieldErrors FlightMetricsConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("step_threshold_m", step_threshold_m, &errors);
  RequirePositive("settle_band_m", settle_band_m, &errors);
  RequireNonNegative("settle_hold_s", settle_hold_s, &errors);
  RequireNonNegative("floor_clearance_m", floor_clearance_m, &errors);
  RequirePositive("clearance_3d_range_m", clearance_3d_range_m, &errors);
  return errors;
}

namespace {

/// Fills settled / adjustment_time_s / overshoot_m for the event starting at
/// sample `begin`, looking no further than sample `end` (exclusive).
void AnalyseEvent(const FlightTrace& trace, std::size_t begin, std::size_t end, double set_clearance_m,
                  const FlightMetricsConfig& config, TerrainStepEvent* event) {
  // A step up lowers the clearance, so the vehicle climbs: overshoot is clearance above the set value.
  const double direction = event->step_m > 0.0 ? 1.0 : -1.0;
  double overshoot = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    overshoot = std::max(overshoot, direction * (trace[i].clearance_m - set_clearance_m));
  }
  event->overshoot_m = overshoot;

  // Rise time: 10% -> 90% recovery of the error present at the event.
  const double initial_error = trace[begin].clearance_m - set_clearance_m;
  if (std::abs(initial_error) > config.settle_band_m) {
    std::optional<double> t10;
    for (std::size_t i = begin; i < end; ++i) {
      const double recovered = 1.0 - (trace[i].clearance_m - set_clearance_m) / initial_error;
      if (!t10 && recovered >= 0.1) t10 = trace[i].time_s;
      if (t10 && recovered >= 0.9) {
        event->rise_time_s = trace[i].time_s - *t10;
        break;
      }
    }
  }

  std::size_t window_start = end;  // start of the current in-band run, end = none
  for (std::size_t i = begin; i < end; ++i) {
    const bool in_band = std::abs(trace[i].clearance_m - set_clearance_m) <= config.settle_band_m;
    if (!in_band) {
      window_start = end;
      continue;
    }
    if (window_start == end) window_start = i;
    if (trace[i].time_s - trace[window_start].time_s >= config.settle_hold_s - 1e-9) {
      event->settled = true;
      event->adjustment_time_s = trace[window_start].time_s - event->time_s;
      return;
    }
  }
}

}  // namespace

FlightMetrics ComputeFlightMetrics(const FlightTrace& trace, double set_clearance_m,
                                   const FlightMetricsConfig& config) {
  FlightMetrics metrics;
  if (trace.empty()) return metrics;

  std::vector<std::size_t> starts;
  metrics.min_clearance_m = std::numeric_limits<double>::infinity();
  double squared_error = 0.0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const TraceSample& sample = trace[i];
    metrics.min_clearance_m = std::min(metrics.min_clearance_m, sample.clearance_m);
    const double error = sample.clearance_m - set_clearance_m;
    squared_error += error * error;
    metrics.max_tracking_error_m = std::max(metrics.max_tracking_error_m, std::abs(error));
    if (i > 0) {
      const double dt = sample.time_s - trace[i - 1].time_s;
      if (sample.motor_saturated) metrics.motor_saturation_time_s += dt;
      const double step = sample.terrain_height_m - trace[i - 1].terrain_height_m;
      if (std::abs(step) > config.step_threshold_m) {
        TerrainStepEvent event;
        event.kind = step > 0.0 ? "step_up" : "step_down";
        event.time_s = sample.time_s;
        event.x_m = sample.position_m[0];
        event.step_m = step;
        metrics.events.push_back(event);
        starts.push_back(i);
      }
    }
  }
  metrics.rms_tracking_error_m = std::sqrt(squared_error / static_cast<double>(trace.size()));

  std::vector<double> absolute_errors;
  absolute_errors.reserve(trace.size());
  double estimate_squared = 0.0;
  std::size_t estimate_samples = 0;
  bool estimator_running = false;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const TraceSample& sample = trace[i];
    absolute_errors.push_back(std::abs(sample.clearance_m - set_clearance_m));
    if (i > 0 && sample.clearance_m < config.floor_clearance_m) {
      metrics.time_below_floor_s += sample.time_s - trace[i - 1].time_s;
    }
    if (!std::isnan(sample.clearance_3d_m)) {
      metrics.min_clearance_3d_m = std::isnan(metrics.min_clearance_3d_m)
                                       ? sample.clearance_3d_m
                                       : std::min(metrics.min_clearance_3d_m, sample.clearance_3d_m);
    }
    estimator_running = estimator_running || sample.range_valid;
    if (estimator_running && std::isfinite(sample.clearance_m)) {
      const double error = sample.height_estimate_m - sample.clearance_m;
      estimate_squared += error * error;
      ++estimate_samples;
      metrics.height_estimate_error_max_m = std::max(metrics.height_estimate_error_max_m, std::abs(error));
    }
  }
  if (estimate_samples > 0) {
    metrics.height_estimate_error_rms_m = std::sqrt(estimate_squared / static_cast<double>(estimate_samples));
  }
  const double h = 0.95 * static_cast<double>(absolute_errors.size() - 1);  // type 7, as results/statistics.h
  const auto below = static_cast<std::size_t>(h);
  const std::size_t above = std::min(below + 1, absolute_errors.size() - 1);
  // The two order statistics of a full sort, in linear time: the below-th
  // smallest, then the smallest of the larger part.
  const auto below_it = absolute_errors.begin() + static_cast<std::ptrdiff_t>(below);
  std::nth_element(absolute_errors.begin(), below_it, absolute_errors.end());
  const double below_value = *below_it;
  const double above_value = above == below ? below_value : *std::min_element(below_it + 1, absolute_errors.end());
  metrics.p95_tracking_error_m = below_value + (h - static_cast<double>(below)) * (above_value - below_value);
  for (std::size_t e = 0; e < metrics.events.size(); ++e) {
    const std::size_t end = e + 1 < starts.size() ? starts[e + 1] : trace.size();
    AnalyseEvent(trace, starts[e], end, set_clearance_m, config, &metrics.events[e]);
  }
  return metrics;
}

}  // namespace ridgeline::results
