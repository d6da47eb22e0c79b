#include "world/world_spec.h"

#include <cmath>
#include <string>
#include <utility>

namespace ridgeline::world {

FieldErrors BoxObstacle::Validate() const {
  FieldErrors errors;
  RequireFinite("center_xy_m/0", center_xy_m.x(), &errors);
  RequireFinite("center_xy_m/1", center_xy_m.y(), &errors);
  for (int axis = 0; axis < 3; ++axis) {
    RequirePositive("size_m/" + std::to_string(axis), size_m[axis], &errors);
  }
  return errors;
}

FieldErrors WorldSpec::Validate() const {
  FieldErrors errors;
  RequireFinite("ground_height_m", ground_height_m, &errors);
  RequireInRange("octomap_resolution_m", octomap_resolution_m, 0.005, 1.0, &errors);
  for (const auto& [name, range] : {std::pair{"x_range_m", x_range_m}, std::pair{"y_range_m", y_range_m}}) {
    if (!(range.allFinite() && range[1] > range[0])) {
      errors.push_back({name, "expected [min, max] with max > min, found [" + FormatValue(range[0]) +
                                  ", " + FormatValue(range[1]) + "]"});
    }
  }
  if (!(std::isfinite(ceiling_m) && ceiling_m > ground_height_m)) {
    errors.push_back({"ceiling_m", "expected a number above ground_height_m (" +
                                       FormatValue(ground_height_m) + "), found " +
                                       FormatValue(ceiling_m)});
  }
  if (errors.empty()) {
    const double columns = (x_range_m[1] - x_range_m[0]) * (y_range_m[1] - y_range_m[0]) /
                           (octomap_resolution_m * octomap_resolution_m);
    if (columns > kMaxVoxelColumns) {
      errors.push_back({"octomap_resolution_m",
                        "the corridor needs " + FormatValue(columns) +
                            " voxel columns at this resolution; the limit is " +
                            FormatValue(kMaxVoxelColumns) + " (coarsen the map or shrink the extent)"});
    }
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    AppendNested("boxes/" + std::to_string(i), boxes[i].Validate(), &errors);
  }
  return errors;
}

}  // namespace ridgeline::world
