#include "world/surface_region.h"

#include <cmath>

namespace ridgeline::world {

FieldErrors SurfaceRegion::Validate() const {
  FieldErrors errors;
  for (const auto& [name, range] : {std::pair{"x_range_m", x_range_m}, std::pair{"y_range_m", y_range_m}}) {
    if (!(range.allFinite() && range[1] > range[0])) {
      errors.push_back({name, "expected [min, max] with max > min, found [" + FormatValue(range[0]) + ", " +
                                  FormatValue(range[1]) + "]"});
    }
  }
  RequireInRange("specular_half_angle_deg", specular_half_angle_deg, 0.0, 90.0, &errors);
  RequireInRange("canopy_height_m", canopy_height_m, 0.0, 100.0, &errors);
  if (!(std::isfinite(mean_penetration_m) && mean_penetration_m > 0.0 && mean_penetration_m <= 100.0)) {
    errors.push_back({"mean_penetration_m", "expected a number in (0, 100], found " + FormatValue(mean_penetration_m)});
  }
  RequireInRange("ground_return_probability", ground_return_probability, 0.0, 1.0, &errors);
  return errors;
}

const SurfaceRegion* SurfaceRegionAt(const std::vector<SurfaceRegion>& regions, double x_m, double y_m) {
  for (const SurfaceRegion& region : regions) {
    if (region.Contains(x_m, y_m)) return &region;
  }
  return nullptr;
}

}  // namespace ridgeline::world
