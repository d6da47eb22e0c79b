#pragma once
/// @file
/// Surface regions of the ground: areas whose surface returns a laser beam
/// differently from bare ground (water, a vegetation canopy). They change
/// only what the rangefinder reads (vehicle/surface_return.h); the collision
/// world, the clearance and every other query keep the bare terrain.

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <utility>
#include <vector>

#include "core/field_error.h"

namespace ridgeline::world {

/// What covers the ground inside a surface region.
enum class SurfaceKind {
  kWater,   ///< "water": specular; a return only near normal incidence.
  kCanopy,  ///< "canopy": vegetation; returns from within the canopy layer.
};

/// Spec names of SurfaceKind (core/enum_names.h).
constexpr std::array<std::pair<SurfaceKind, std::string_view>, 2> EnumNames(SurfaceKind /*unused*/) {
  return {{{SurfaceKind::kWater, "water"}, {SurfaceKind::kCanopy, "canopy"}}};
}

/// An axis-aligned rectangle of the ground with a surface kind.
///
/// Water: the surface is the terrain (flat water is flat terrain); a beam
/// whose angle of incidence theta = acos(-d_z) (d the unit beam direction)
/// is within specular_half_angle_deg returns from the terrain, any other
/// beam has no return (the sensor reports it per its out_of_range_report).
///
/// Canopy: a layer of height canopy_height_m above the terrain. A beam that
/// would hit the terrain at ground height z_g enters the layer at
/// z_e = min(origin z, z_g + canopy_height_m); with probability
/// ground_return_probability it passes a gap and returns from the ground,
/// else it returns after a vertical penetration depth
/// delta ~ Exp(mean_penetration_m) below z_e (Beer-Lambert), truncated at
/// the ground (delta >= z_e - z_g returns from the ground). The canopy is
/// soft: the vehicle flies through it without contact.
struct SurfaceRegion {
  SurfaceKind kind = SurfaceKind::kWater;  ///< Surface kind.
  Eigen::Vector2d x_range_m{0.0, 0.0};     ///< Extent along world x [m] (min, max).
  Eigen::Vector2d y_range_m{0.0, 0.0};     ///< Extent along world y [m] (min, max).
  double specular_half_angle_deg = 2.0;    ///< Water: half-angle of the specular cone about the vertical [deg].
  double canopy_height_m = 2.0;            ///< Canopy: top of the layer above the terrain [m].
  double mean_penetration_m = 0.5;         ///< Canopy: mean vertical penetration depth of the beam [m].
  double ground_return_probability = 0.0;  ///< Canopy: probability a beam passes a gap to the ground [-].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Required("kind", kind);
    visitor.Required("x_range_m", x_range_m);
    visitor.Required("y_range_m", y_range_m);
    visitor.Optional("specular_half_angle_deg", specular_half_angle_deg);
    visitor.Optional("canopy_height_m", canopy_height_m);
    visitor.Optional("mean_penetration_m", mean_penetration_m);
    visitor.Optional("ground_return_probability", ground_return_probability);
  }
  FieldErrors Validate() const;
  bool operator==(const SurfaceRegion&) const = default;

  /// True when (x, y) lies inside or on the rectangle.
  bool Contains(double x_m, double y_m) const {
    return x_m >= x_range_m[0] && x_m <= x_range_m[1] && y_m >= y_range_m[0] && y_m <= y_range_m[1];
  }
};

/// The first region of `regions` containing (x, y), or nullptr (bare ground).
const SurfaceRegion* SurfaceRegionAt(const std::vector<SurfaceRegion>& regions, double x_m, double y_m);

}  // namespace ridgeline::world
