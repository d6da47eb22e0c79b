#include "results/flight_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/huge_pages.h"

namespace ridgeline::results {

FieldErrors FlightMetricsConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("step_threshold_m", step_threshold_m, &errors);
  RequirePositive("step_distance_m", step_distance_m, &errors);
  RequirePositive("settle_band_m", settle_band_m, &errors);
  RequireNonNegative("settle_hold_s", settle_hold_s, &errors);
  RequireNonNegative("floor_clearance_m", floor_clearance_m, &errors);
  RequirePositive("clearance_3d_range_m", clearance_3d_range_m, &errors);
  return errors;
}

namespace {

/// Fills settled / adjustment_time_s / overshoot_m / rise_time_s for the event
/// starting at sample `begin`, looking no further than sample `end` (exclusive).
void AnalyseEvent(const std::vector<double>& time_s, const std::vector<double>& clearance, std::size_t begin,
                  std::size_t end, double set_clearance_m, const FlightMetricsConfig& config, TerrainStepEvent* event) {
  // A step up lowers the clearance, so the vehicle climbs: overshoot is clearance above the set value.
  const double direction = event->step_m > 0.0 ? 1.0 : -1.0;
  double overshoot = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    overshoot = std::max(overshoot, direction * (clearance[i] - set_clearance_m));
  }
  event->overshoot_m = overshoot;

  // Rise time: 10% -> 90% recovery of the error present at the event.
  const double initial_error = clearance[begin] - set_clearance_m;
  if (std::abs(initial_error) > config.settle_band_m) {
    std::optional<double> t10;
    for (std::size_t i = begin; i < end; ++i) {
      const double recovered = 1.0 - (clearance[i] - set_clearance_m) / initial_error;
      if (!t10 && recovered >= 0.1) t10 = time_s[i];
      if (t10 && recovered >= 0.9) {
        event->rise_time_s = time_s[i] - *t10;
        break;
      }
    }
  }

  // Settling: the last entry into the band, held to the end of the interval.
  std::size_t settle = begin;
  for (std::size_t i = end; i > begin; --i) {
    if (std::abs(clearance[i - 1] - set_clearance_m) > config.settle_band_m) {
      settle = i;
      break;
    }
  }
  if (settle < end && time_s[end - 1] - time_s[settle] >= config.settle_hold_s - 1e-9) {
    event->settled = true;
    event->adjustment_time_s = time_s[settle] - event->time_s;
  }
}

struct EventSpan {
  std::size_t first = 0;  ///< First sample whose windowed change exceeds the threshold.
  std::size_t base = 0;   ///< Sample the change of `first` is measured from.
  std::size_t last = 0;   ///< Last sample of the run.
};

/// Terrain-step events: runs of samples whose terrain change over the
/// preceding step_distance_m of track, within the current strictly monotone
/// stretch of the terrain profile, exceeds step_threshold_m with one sign.
std::vector<EventSpan> FindSteps(const MetricsSeries& series, const FlightMetricsConfig& config) {
  std::vector<EventSpan> spans;
  const std::size_t count = series.size();
  if (count < 2) return spans;
  const std::vector<double>& terrain = series.terrain_height_m;
  std::vector<double> along(count, 0.0);
  std::size_t stretch_start = 0;  // sample before the first change of the current monotone stretch
  int stretch_sign = 0;
  std::size_t base = 0;
  int run_sign = 0;
  for (std::size_t i = 1; i < count; ++i) {
    along[i] = along[i - 1] + std::hypot(series.x_m[i] - series.x_m[i - 1], series.y_m[i] - series.y_m[i - 1]);
    const double difference = terrain[i] - terrain[i - 1];
    int sign = 0;
    if (difference > 0.0) sign = 1;
    if (difference < 0.0) sign = -1;
    if (sign == 0 || sign != stretch_sign) {
      stretch_sign = sign;
      stretch_start = i - 1;
    }
    base = std::max(base, stretch_start);
    while (base + 1 < i && along[i] - along[base + 1] >= config.step_distance_m) ++base;
    const double change = sign == 0 ? 0.0 : terrain[i] - terrain[base];
    const int change_sign = std::abs(change) > config.step_threshold_m ? (change > 0.0 ? 1 : -1) : 0;
    if (change_sign != 0 && change_sign == run_sign) {
      spans.back().last = i;
    } else if (change_sign != 0) {
      spans.push_back({i, base, i});
    }
    run_sign = change_sign;
  }
  return spans;
}

}  // namespace

void MetricsSeries::Append(const TraceSample& sample) {
  time_s.push_back(sample.time_s);
  x_m.push_back(sample.position_m[0]);
  y_m.push_back(sample.position_m[1]);
  terrain_height_m.push_back(sample.terrain_height_m);
  clearance_m.push_back(sample.clearance_m);
  clearance_3d_m.push_back(sample.clearance_3d_m);
  height_estimate_m.push_back(sample.height_estimate_m);
  range_valid.push_back(sample.range_valid);
  motor_saturated.push_back(sample.motor_saturated);
}

void MetricsSeries::Reserve(std::size_t steps) {
  ReserveOnHugePages(&time_s, steps);
  ReserveOnHugePages(&x_m, steps);
  ReserveOnHugePages(&y_m, steps);
  ReserveOnHugePages(&terrain_height_m, steps);
  ReserveOnHugePages(&clearance_m, steps);
  ReserveOnHugePages(&clearance_3d_m, steps);
  ReserveOnHugePages(&height_estimate_m, steps);
  range_valid.reserve(steps);
  motor_saturated.reserve(steps);
}

MetricsSeries MetricsSeries::FromTrace(const FlightTrace& trace) {
  MetricsSeries series;
  series.Reserve(trace.size());
  for (const TraceSample& sample : trace) series.Append(sample);
  return series;
}

FlightMetrics ComputeFlightMetrics(const FlightTrace& trace, double set_clearance_m, const FlightMetricsConfig& config,
                                   TraceEnd end) {
  return ComputeFlightMetrics(MetricsSeries::FromTrace(trace), set_clearance_m, config, end);
}

FlightMetrics ComputeFlightMetrics(const MetricsSeries& series, double set_clearance_m,
                                   const FlightMetricsConfig& config, TraceEnd end) {
  FlightMetrics metrics;
  if (series.empty()) return metrics;
  const std::size_t count = series.size();
  const std::vector<double>& time_s = series.time_s;

  // Clearance as the metrics count it: the contact of a crash is clearance 0.
  std::vector<double> clearance = series.clearance_m;
  const bool contact = end == TraceEnd::kContact;
  if (contact) clearance.back() = 0.0;

  // Event e is analysed from its first sample up to where the terrain change
  // of event e + 1 began (its base sample, included).
  std::vector<std::size_t> starts;
  std::vector<std::size_t> change_begins;
  for (const EventSpan& span : FindSteps(series, config)) {
    TerrainStepEvent event;
    event.step_m = series.terrain_height_m[span.last] - series.terrain_height_m[span.base];
    event.kind = event.step_m > 0.0 ? "step_up" : "step_down";
    event.time_s = time_s[span.first];
    event.x_m = series.x_m[span.first];
    metrics.events.push_back(event);
    starts.push_back(span.first);
    change_begins.push_back(span.base);
  }

  metrics.min_clearance_m = std::numeric_limits<double>::infinity();
  double squared_error = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    metrics.min_clearance_m = std::min(metrics.min_clearance_m, clearance[i]);
    const double error = clearance[i] - set_clearance_m;
    squared_error += error * error;
    metrics.max_tracking_error_m = std::max(metrics.max_tracking_error_m, std::abs(error));
    if (i > 0 && series.motor_saturated[i]) metrics.motor_saturation_time_s += time_s[i] - time_s[i - 1];
  }
  metrics.rms_tracking_error_m = std::sqrt(squared_error / static_cast<double>(count));

  std::vector<double> absolute_errors;
  absolute_errors.reserve(count);
  double estimate_squared = 0.0;
  std::size_t estimate_samples = 0;
  bool estimator_running = false;
  for (std::size_t i = 0; i < count; ++i) {
    absolute_errors.push_back(std::abs(clearance[i] - set_clearance_m));
    if (i > 0 && clearance[i] < config.floor_clearance_m) {
      metrics.time_below_floor_s += time_s[i] - time_s[i - 1];
    }
    const double clearance_3d = contact && i + 1 == count ? 0.0 : series.clearance_3d_m[i];
    if (!std::isnan(clearance_3d)) {
      metrics.min_clearance_3d_m =
          std::isnan(metrics.min_clearance_3d_m) ? clearance_3d : std::min(metrics.min_clearance_3d_m, clearance_3d);
    }
    estimator_running = estimator_running || series.range_valid[i];
    if (estimator_running && std::isfinite(series.clearance_m[i])) {
      const double error = series.height_estimate_m[i] - series.clearance_m[i];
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
    const std::size_t next = e + 1 < starts.size() ? std::max(starts[e] + 1, change_begins[e + 1] + 1) : count;
    AnalyseEvent(time_s, clearance, starts[e], next, set_clearance_m, config, &metrics.events[e]);
  }
  return metrics;
}

}  // namespace ridgeline::results
