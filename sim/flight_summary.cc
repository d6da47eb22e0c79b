#include "sim/flight_summary.h"

#include <cmath>

namespace ridgeline::sim {

nlohmann::json SummaryToJson(const FlightSummary& summary) {
  nlohmann::json json;
  json["outcome"] = results::OutcomeName(summary.outcome);
  json["crashed"] = summary.outcome == FlightOutcome::kCrashed;
  json["flown_s"] = summary.flown_s;
  if (summary.outcome == FlightOutcome::kDiverged) json["divergence"] = DivergenceReasonName(summary.divergence);
  if (summary.world_exit) {
    json["left_world"] = {
        {"t_s", summary.world_exit->time_s},
        {"position_m",
         {summary.world_exit->position_m.x(), summary.world_exit->position_m.y(), summary.world_exit->position_m.z()}}};
  }
  if (summary.crash) {
    json["crash"] = {
        {"t_s", summary.crash->time_s},
        {"position_m", {summary.crash->position_m.x(), summary.crash->position_m.y(), summary.crash->position_m.z()}}};
  } else {
    json["crash"] = nullptr;
  }
  nlohmann::json events = nlohmann::json::array();
  for (const results::TerrainStepEvent& event : summary.metrics.events) {
    nlohmann::json item;
    item["kind"] = event.kind;
    item["t_s"] = event.time_s;
    item["x_m"] = event.x_m;
    item["step_m"] = event.step_m;
    item["settled"] = event.settled;
    item["adjustment_time_s"] =
        event.adjustment_time_s ? nlohmann::json(*event.adjustment_time_s) : nlohmann::json(nullptr);
    item["overshoot_m"] = event.overshoot_m;
    item["rise_time_s"] = event.rise_time_s ? nlohmann::json(*event.rise_time_s) : nlohmann::json(nullptr);
    events.push_back(item);
  }
  json["events"] = events;
  json["min_clearance_m"] = summary.metrics.min_clearance_m;
  json["rms_tracking_error_m"] = summary.metrics.rms_tracking_error_m;
  json["max_tracking_error_m"] = summary.metrics.max_tracking_error_m;
  json["motor_saturation_time_s"] = summary.metrics.motor_saturation_time_s;
  json["p95_tracking_error_m"] = summary.metrics.p95_tracking_error_m;
  json["time_below_floor_s"] = summary.metrics.time_below_floor_s;
  json["height_estimate_error_rms_m"] = summary.metrics.height_estimate_error_rms_m;
  json["height_estimate_error_max_m"] = summary.metrics.height_estimate_error_max_m;
  json["min_clearance_3d_m"] = std::isnan(summary.metrics.min_clearance_3d_m)
                                   ? nlohmann::json(nullptr)
                                   : nlohmann::json(summary.metrics.min_clearance_3d_m);
  json["estimator"] = {{"range_fused", summary.range_samples_fused},
                       {"range_rejected", summary.range_samples_rejected},
                       {"name", summary.estimator_name},
                       {"barometer_fused", summary.barometer_samples_fused},
                       {"barometer_rejected", summary.barometer_samples_rejected},
                       {"terrain_resets", summary.terrain_resets}};
  return json;
}

}  // namespace ridgeline::sim
