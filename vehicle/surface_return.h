#pragma once
/// @file
/// What a laser beam returns from the surface regions of the world
/// (world/surface_region.h): water and vegetation canopy. The model acts on
/// the exact terrain hit of one ray and draws from its own stream.

#include "core/random_stream.h"
#include "world/ray.h"
#include "world/world_geometry.h"

namespace ridgeline::vehicle {

/// Return model of the surface regions of a world.
///
/// For a ray whose first hit lies on the terrain (not on an obstacle) inside
/// a region (the first listed that contains the hit point, x/y):
/// - water: a return from the terrain when the angle of incidence
///   theta = acos(-d_z) <= specular_half_angle_deg, else no return;
/// - canopy: with z_g the terrain height at the hit and
///   z_e = min(origin z, z_g + canopy_height_m), a ground return with
///   probability ground_return_probability, else a return at vertical depth
///   delta = -mean_penetration_m ln(1 - U) below z_e, range
///   (origin z - z_e + delta) / (-d_z), or the ground return when
///   delta >= z_e - z_g (truncated at the ground).
/// Every call draws two uniforms (gap, depth), hit or not, so the stream's
/// position depends only on the number of rays cast.
class SurfaceReturn {
 public:
  explicit SurfaceReturn(RandomStream stream) : stream_(stream) {}

  /// The return of `ray` given its geometric first hit `hit` in `geometry`
  /// (null or without surface regions: `hit` unchanged).
  world::RayHit Apply(const world::Ray& ray, const world::RayHit& hit, const world::WorldGeometry* geometry);

  /// Counts of rays the regions changed.
  struct Counts {
    long water_no_return = 0;  ///< Rays over water outside the specular cone.
    long water_specular = 0;   ///< Rays over water inside it (a terrain return).
    long canopy_returns = 0;   ///< Rays returned from within a canopy.
    long canopy_ground = 0;    ///< Rays over a canopy returned from the ground (gap or truncation).
  };
  const Counts& counts() const { return counts_; }

 private:
  RandomStream stream_;
  Counts counts_;
};

}  // namespace ridgeline::vehicle
