#include "sim/world_extent.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

namespace ridgeline::sim {
namespace {

/// Bounding box of the mission's planned track, world x/y [m].
std::pair<Eigen::Vector2d, Eigen::Vector2d> TrackBox(const MissionSpec& mission) {
  const double heading_rad = mission.heading_deg * std::numbers::pi / 180.0;
  const Eigen::Vector2d end = mission.start_xy_m + Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad)) *
                                                       (mission.speed_m_s * mission.duration_s);
  return {mission.start_xy_m.cwiseMin(end), mission.start_xy_m.cwiseMax(end)};
}

}  // namespace

FlyableRegion MakeFlyableRegion(const ScenarioSpec& scenario) {
  const vehicle::RangefinderConfig& rangefinder = scenario.sensors.rangefinder;
  const auto& box = scenario.vehicle.collision_half_extents_m;
  const auto& mount = rangefinder.mount_position_body_m;
  const double beam_angle_rad =
      std::abs(rangefinder.mount_pitch_deg) * std::numbers::pi / 180.0 + 0.5 * rangefinder.beam_divergence_rad;
  FlyableRegion region;
  region.margin_m = std::hypot(box[0], box[1]) + std::hypot(mount[0], mount[1]) +
                    scenario.mission.set_clearance_m * std::tan(beam_angle_rad);
  const world::WorldSpec& world = scenario.world;
  region.low_m = Eigen::Vector2d(world.x_range_m[0], world.y_range_m[0]).array() + region.margin_m;
  region.high_m = Eigen::Vector2d(world.x_range_m[1], world.y_range_m[1]).array() - region.margin_m;
  if (world.build == world::WorldBuild::kMissionReach) {
    const auto [track_low, track_high] = TrackBox(scenario.mission);
    region.low_m = region.low_m.cwiseMax((track_low.array() - world.reach_m).matrix());
    region.high_m = region.high_m.cwiseMin((track_high.array() + world.reach_m).matrix());
  }
  return region;
}

std::optional<world::BuildRegion> MissionBuildRegion(const ScenarioSpec& scenario) {
  const world::WorldSpec& world = scenario.world;
  if (world.build != world::WorldBuild::kMissionReach) return std::nullopt;
  const FlyableRegion flyable = MakeFlyableRegion(scenario);
  const auto [track_low, track_high] = TrackBox(scenario.mission);
  const double grow = world.reach_m + flyable.margin_m;
  const world::BuildRegion extent = world.Extent();
  world::BuildRegion region;
  region.low_m = extent.low_m.cwiseMax((track_low.array() - grow).matrix());
  region.high_m = extent.high_m.cwiseMin((track_high.array() + grow).matrix());
  region.high_m = region.high_m.cwiseMax(region.low_m);  // a track wholly outside the extent: an empty region
  return region;
}

std::optional<TrackExit> PlannedTrackExit(const ScenarioSpec& scenario) {
  const FlyableRegion region = MakeFlyableRegion(scenario);
  const MissionSpec& mission = scenario.mission;
  const double heading_rad = mission.heading_deg * std::numbers::pi / 180.0;
  const Eigen::Vector2d velocity = Eigen::Vector2d(std::cos(heading_rad), std::sin(heading_rad)) * mission.speed_m_s;
  const Eigen::Vector2d& start = mission.start_xy_m;
  if (!region.Contains(start)) return TrackExit{0.0, start};
  // The track is a segment and the region convex: it leaves iff its end lies
  // outside, first where it crosses the nearest bounding line.
  const Eigen::Vector2d end = start + velocity * mission.duration_s;
  if (region.Contains(end)) return std::nullopt;
  double exit_s = mission.duration_s;
  for (int axis = 0; axis < 2; ++axis) {
    const double v = velocity[axis];
    if (v > 0.0) exit_s = std::min(exit_s, (region.high_m[axis] - start[axis]) / v);
    if (v < 0.0) exit_s = std::min(exit_s, (region.low_m[axis] - start[axis]) / v);
  }
  return TrackExit{exit_s, start + velocity * exit_s};
}

void LeavingTracks::Check(int first_flight, int last_flight, const std::string& variant, const ScenarioSpec& scenario) {
  const std::optional<TrackExit> track_exit = PlannedTrackExit(scenario);
  if (!track_exit) return;
  count_ += last_flight - first_flight + 1;
  std::vector<std::pair<int, int>>& ranges = flights_[variant];
  if (!ranges.empty() && ranges.back().second + 1 == first_flight) {
    ranges.back().second = last_flight;
  } else {
    ranges.emplace_back(first_flight, last_flight);
  }
  if (first_.empty()) {
    const FlyableRegion region = MakeFlyableRegion(scenario);
    std::ostringstream text;
    text.precision(4);
    text << "flight " << first_flight << " of " << variant << " leaves x in [" << region.low_m.x() << ", "
         << region.high_m.x() << "], y in [" << region.low_m.y() << ", " << region.high_m.y()
         << "] m at t = " << track_exit->time_s << " s, (" << track_exit->position_m.x() << ", "
         << track_exit->position_m.y() << ") m";
    first_ = text.str();
  }
}

std::string LeavingTracks::Warning(const std::string& source) const {
  if (count_ == 0) return "";
  constexpr std::size_t kMaxRangesShown = 40;
  std::ostringstream text;
  text << "warning: " << source << ": the planned track (start, heading, speed, duration) of " << count_
       << " (flight, variant) pairs leaves the world (x_range_m, y_range_m less the vehicle's size and the "
          "rangefinder's footprint); they will end as left_world, no evidence; ";
  for (const auto& [variant, ranges] : flights_) {
    text << "variant " << variant << ": flights ";
    for (std::size_t i = 0; i < ranges.size() && i < kMaxRangesShown; ++i) {
      text << (i ? ", " : "") << ranges[i].first;
      if (ranges[i].second > ranges[i].first) text << "-" << ranges[i].second;
    }
    if (ranges.size() > kMaxRangesShown) text << ", ... (" << ranges.size() - kMaxRangesShown << " more ranges)";
    text << "; ";
  }
  text << "first: " << first_;
  return text.str();
}

}  // namespace ridgeline::sim
