#pragma once
/// @file
/// Where a flight may fly: the world's extent less the vehicle's size and the
/// rangefinder's footprint, and the check of a mission's planned track
/// against it (before flying) and of the vehicle (while flying).

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/scenario_spec.h"

namespace ridgeline::sim {

/// The flyable region of a scenario: the rectangle x_range_m x y_range_m of
/// its world shrunk on every side by `margin_m`, where
///     margin = hypot(e_x, e_y) + hypot(s_x, s_y) + c tan(|pitch| + divergence / 2)
/// with e the vehicle's collision half extents (the box's reach at any yaw),
/// s the rangefinder's mount position in the body, pitch its mount pitch,
/// divergence its full beam angle and c the mission's set clearance (the
/// beam's footprint on level ground, at level attitude). Inside it, the
/// collision box, the rotors and every rangefinder ray reach only ground that
/// both the exact world and the rangefinder's map hold.
struct FlyableRegion {
  Eigen::Vector2d low_m = Eigen::Vector2d::Zero();   ///< Lower corner, world x/y [m].
  Eigen::Vector2d high_m = Eigen::Vector2d::Zero();  ///< Upper corner, world x/y [m] (below low_m when the world is
                                                     ///< narrower than twice the margin).
  double margin_m = 0.0;                             ///< Inset from the world's extent [m].

  /// True when the vehicle's centre (x, y) lies inside the region (edges included).
  bool Contains(const Eigen::Vector2d& xy_m) const {
    return xy_m.x() >= low_m.x() && xy_m.x() <= high_m.x() && xy_m.y() >= low_m.y() && xy_m.y() <= high_m.y();
  }
};

/// The flyable region of `scenario` (see FlyableRegion). With world.build
/// "mission_reach" it is further limited to the planned track's bounding box
/// grown by world.reach_m on every side.
FlyableRegion MakeFlyableRegion(const ScenarioSpec& scenario);

/// What a flight of `scenario` builds of its world: nullopt (the whole
/// extent) with world.build "extent"; with "mission_reach", the planned
/// track's bounding box (start to start + speed * duration * (cos heading,
/// sin heading)) grown on every side by world.reach_m plus the flyable margin,
/// within the extent. The flyable region then lies inside it by the margin,
/// so the vehicle, its rotors and the rangefinder's footprint reach only
/// built ground.
std::optional<world::BuildRegion> MissionBuildRegion(const ScenarioSpec& scenario);

/// Where a planned track first leaves its flyable region.
struct TrackExit {
  double time_s = 0.0;                                   ///< Mission time of the exit [s].
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< Track point there, world x/y [m].
};

/// The mission's planned track, start + speed t (cos heading, sin heading)
/// for t in [0, duration], against the flyable region: the first point
/// outside it, or nullopt when the whole track stays inside.
std::optional<TrackExit> PlannedTrackExit(const ScenarioSpec& scenario);

/// The (flight, variant) pairs of a campaign whose planned track leaves
/// its world, gathered for the warning of `validate` and `run --dry-run`.
class LeavingTracks {
 public:
  /// Checks the scenario flights first..last of `variant` fly (the same
  /// track: one scenario) and records them when its track leaves.
  void Check(int first_flight, int last_flight, const std::string& variant, const ScenarioSpec& scenario);
  /// (flight, variant) pairs recorded.
  long count() const { return count_; }
  /// "" when none; else one warning naming `source`, the count, every
  /// variant's flight indices (as ranges) and the first exit.
  std::string Warning(const std::string& source) const;

 private:
  long count_ = 0;
  std::map<std::string, std::vector<std::pair<int, int>>> flights_;  // variant -> [first, last] ranges, ascending
  std::string first_;                                                // description of the first exit recorded
};

}  // namespace ridgeline::sim
