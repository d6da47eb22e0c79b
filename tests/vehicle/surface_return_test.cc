#include "vehicle/surface_return.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vehicle/rangefinder.h"
#include "world/occupancy_map.h"

namespace ridgeline::vehicle {
namespace {

/// Flat ground at z = 0.5 m; water over x in [0, 10], a canopy over x in [-10, 0).
world::WorldSpec SurfaceWorld(double canopy_height_m, double mean_penetration_m, double ground_probability) {
  world::WorldSpec spec;
  spec.ground_height_m = 0.5;
  spec.x_range_m = Eigen::Vector2d(-12.0, 12.0);
  spec.y_range_m = Eigen::Vector2d(-5.0, 5.0);
  world::SurfaceRegion water;
  water.kind = world::SurfaceKind::kWater;
  water.x_range_m = Eigen::Vector2d(0.0, 10.0);
  water.y_range_m = Eigen::Vector2d(-5.0, 5.0);
  water.specular_half_angle_deg = 2.0;
  world::SurfaceRegion canopy;
  canopy.kind = world::SurfaceKind::kCanopy;
  canopy.x_range_m = Eigen::Vector2d(-10.0, -1e-9);
  canopy.y_range_m = Eigen::Vector2d(-5.0, 5.0);
  canopy.canopy_height_m = canopy_height_m;
  canopy.mean_penetration_m = mean_penetration_m;
  canopy.ground_return_probability = ground_probability;
  spec.surfaces = {water, canopy};
  return spec;
}

world::Ray DownRay(double x, double z, double incidence_deg) {
  world::Ray ray;
  ray.origin_m = Eigen::Vector3d(x, 0.0, z);
  const double a = incidence_deg * std::numbers::pi / 180.0;
  ray.direction = Eigen::Vector3d(std::sin(a), 0.0, -std::cos(a));
  return ray;
}

TEST(SurfaceReturnTest, GivenWaterThenOnlyRaysInsideTheSpecularConeReturn) {
  const world::OccupancyMap map(SurfaceWorld(2.0, 0.5, 0.0));
  SurfaceReturn surface(RandomStream(11));
  for (int step = 0; step <= 24; ++step) {
    const double incidence = 0.25 * step;
    const world::Ray ray = DownRay(5.0, 3.5, incidence);
    const world::RayHit exact = map.CastRay(ray);
    ASSERT_TRUE(exact.hit);
    const world::RayHit hit = surface.Apply(ray, exact, map.geometry());
    EXPECT_EQ(hit.hit, incidence <= 2.0) << incidence;
    if (hit.hit) {
      EXPECT_EQ(hit.range_m, exact.range_m) << incidence;
    }
  }
  EXPECT_EQ(surface.counts().water_specular, 9);
  EXPECT_EQ(surface.counts().water_no_return, 16);
  // Bare ground beyond the region returns at every incidence.
  const world::Ray outside = DownRay(11.0, 3.5, 5.0);
  EXPECT_TRUE(surface.Apply(outside, map.CastRay(outside), map.geometry()).hit);
}

TEST(SurfaceReturnTest, GivenACanopyThenTheMeanPenetrationIsTheTruncatedExponentialMean) {
  // Vertical rays from 4.5 m over ground at 0.5 m, canopy top 2.0 m above
  // ground (z 2.5): depth delta ~ Exp(mu), truncated at the ground H = 2 m
  // below the top. E[min(delta, H)] = mu (1 - exp(-H / mu)); P(ground) = exp(-H / mu).
  const double mu = 0.6, height = 2.0;
  const world::OccupancyMap map(SurfaceWorld(height, mu, 0.0));
  SurfaceReturn surface(RandomStream(5, 0, "sensors.rangefinder"));
  const int n = 100000;
  double sum = 0.0;
  int ground = 0;
  for (int i = 0; i < n; ++i) {
    const world::Ray ray = DownRay(-5.0 + 1e-5 * i, 4.5, 0.0);
    const world::RayHit exact = map.CastRay(ray);
    const world::RayHit hit = surface.Apply(ray, exact, map.geometry());
    ASSERT_TRUE(hit.hit);
    ASSERT_LE(hit.range_m, exact.range_m);  // never below the ground
    ASSERT_GE(hit.range_m, 2.0 - 1e-12);    // never above the canopy top
    sum += hit.range_m - 2.0;
    ground += hit.range_m == exact.range_m ? 1 : 0;
  }
  const double mean = mu * (1.0 - std::exp(-height / mu));
  // sigma of min(delta, H) <= mu: a 4-sigma CLT bound.
  EXPECT_NEAR(sum / n, mean, 4.0 * mu / std::sqrt(n));
  const double p = std::exp(-height / mu);
  EXPECT_NEAR(static_cast<double>(ground) / n, p, 4.0 * std::sqrt(p * (1.0 - p) / n));
  EXPECT_EQ(surface.counts().canopy_ground, ground);
  EXPECT_EQ(surface.counts().canopy_returns, n - ground);
}

TEST(SurfaceReturnTest, GivenACanopyWithGapsThenTheGroundReturnsAtTheStatedProbability) {
  const double q = 0.3, mu = 0.4, height = 3.0;
  const world::OccupancyMap map(SurfaceWorld(height, mu, q));
  SurfaceReturn surface(RandomStream(9));
  const int n = 50000;
  int ground = 0;
  for (int i = 0; i < n; ++i) {
    const world::Ray ray = DownRay(-5.0, 6.0, 1.0);
    const world::RayHit exact = map.CastRay(ray);
    ground += surface.Apply(ray, exact, map.geometry()).range_m == exact.range_m ? 1 : 0;
  }
  const double p = q + (1.0 - q) * std::exp(-height / mu);
  EXPECT_NEAR(static_cast<double>(ground) / n, p, 4.0 * std::sqrt(p * (1.0 - p) / n));
}

TEST(SurfaceReturnTest, GivenTheSensorInsideTheCanopyThenPenetrationStartsAtTheSensor) {
  // Sensor 1 m above ground inside a 3 m canopy: returns lie in (0, 1] m.
  const world::OccupancyMap map(SurfaceWorld(3.0, 0.5, 0.0));
  SurfaceReturn surface(RandomStream(3));
  double sum = 0.0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const world::Ray ray = DownRay(-5.0, 1.5, 0.0);
    const world::RayHit hit = surface.Apply(ray, map.CastRay(ray), map.geometry());
    ASSERT_GE(hit.range_m, 0.0);
    ASSERT_LE(hit.range_m, 1.0 + 1e-12);
    sum += hit.range_m;
  }
  EXPECT_NEAR(sum / n, 0.5 * (1.0 - std::exp(-1.0 / 0.5)), 4.0 * 0.5 / std::sqrt(n));
}

TEST(SurfaceReturnTest, GivenAnObstacleInARegionThenItsTopReturnsAsBefore) {
  world::WorldSpec spec = SurfaceWorld(2.0, 0.5, 0.0);
  world::BoxObstacle box;
  box.center_xy_m = Eigen::Vector2d(5.0, 0.0);
  box.size_m = Eigen::Vector3d(1.0, 1.0, 1.0);
  spec.boxes = {box};
  const world::OccupancyMap map(spec);
  SurfaceReturn surface(RandomStream(1));
  const world::Ray ray = DownRay(5.0, 3.5, 10.0);  // outside the specular cone, onto the box top
  const world::RayHit exact = map.CastRay(ray);
  const world::RayHit hit = surface.Apply(ray, exact, map.geometry());
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.range_m, exact.range_m);
}

TEST(SurfaceReturnTest, GivenTheRangefinderOverWaterThenATiltedBeamReportsNoReturn) {
  const world::OccupancyMap map(SurfaceWorld(2.0, 0.5, 0.0));
  RangefinderConfig config;
  Rangefinder level(config, RandomStream(2));
  Rangefinder tilted(config, RandomStream(2));
  VehicleState state;
  state.position_m = Eigen::Vector3d(5.0, 0.0, 2.4);
  EXPECT_TRUE(level.Sample(state, map).valid);
  state.attitude = FromEulerAngles(Eigen::Vector3d(0.0, 0.1, 0.0));  // 5.7 degrees
  EXPECT_FALSE(tilted.Sample(state, map).valid);
  EXPECT_EQ(tilted.surface_counts().water_no_return, 1);
}

TEST(SurfaceReturnTest, GivenBadRegionValuesThenValidateNamesTheJsonPath) {
  world::WorldSpec spec = SurfaceWorld(2.0, 0.5, 0.0);
  spec.surfaces[1].mean_penetration_m = 0.0;
  spec.surfaces[1].ground_return_probability = 1.5;
  spec.surfaces[0].x_range_m = Eigen::Vector2d(3.0, 1.0);
  const FieldErrors errors = spec.Validate();
  ASSERT_EQ(errors.size(), 3U);
  EXPECT_EQ(errors[0].path, "surfaces/0/x_range_m");
  EXPECT_EQ(errors[1].path, "surfaces/1/mean_penetration_m");
  EXPECT_EQ(errors[2].path, "surfaces/1/ground_return_probability");
}

}  // namespace
}  // namespace ridgeline::vehicle
