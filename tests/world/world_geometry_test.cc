#include "world/world_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "core/content_hash.h"
#include "core/random_stream.h"
#include "world/collision_world.h"
#include "world/occupancy_map.h"

namespace ridgeline::world {
namespace {

constexpr double kPi = std::numbers::pi;

WorldSpec Corridor() {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-2.0, 30.0);
  spec.y_range_m = Eigen::Vector2d(-4.0, 4.0);
  spec.terrain.resolution_m = 0.1;
  return spec;
}

WorldSpec RoughWorld(std::uint64_t seed) {
  WorldSpec spec = Corridor();
  spec.seed = seed;
  spec.terrain.fbm.push_back({0.6, 8.0, 5, 0.5, 2.0});
  spec.terrain.ridged.push_back({0.2, 5.0, 3, 0.5, 2.0});
  spec.terrain.steps.push_back({12.0, 0.4, 0.0, 0.0});
  spec.terrain.ditches.push_back({Eigen::Vector2d(20.0, 0.0), 90.0, 0.3, 0.5, 0.1});
  RandomObstacles boxes;
  boxes.per_100m = 40.0;
  spec.random_obstacles.push_back(boxes);
  RandomObstacles poles;
  poles.kind = ObstacleKind::kCylinder;
  poles.per_100m = 30.0;
  poles.size_min_m = Eigen::Vector3d(0.05, 0.0, 0.5);
  poles.size_max_m = Eigen::Vector3d(0.2, 0.0, 2.0);
  spec.random_obstacles.push_back(poles);
  return spec;
}

double Exact(const CollisionWorld& world, double x, double y, double z = 50.0) {
  Ray ray;
  ray.origin_m = Eigen::Vector3d(x, y, z);
  ray.max_range_m = 200.0;
  const RayHit hit = world.CastRay(ray);
  return hit.hit ? z - hit.range_m : std::nan("");
}

TEST(WorldGeometryTest, GivenSinusoidWhenQueriedAtGridNodesThenBulletHeightIsExact) {
  WorldSpec spec = Corridor();
  spec.terrain.sinusoids.push_back({0.3, 4.0, 0.0, 30.0});
  const CollisionWorld world(spec);
  RandomStream random(7, 0, "test");
  for (int n = 0; n < 200; ++n) {
    const double x = -2.0 + 0.1 * std::floor(random.Uniform(0.0, 320.0));
    const double y = -4.0 + 0.1 * std::floor(random.Uniform(0.0, 80.0));
    const double truth = 0.3 * std::sin(2.0 * kPi * x / 4.0 + kPi / 6.0);
    EXPECT_NEAR(Exact(world, x, y), truth, 1e-6) << x << ", " << y;
    EXPECT_NEAR(world.SurfaceHeightAt(x, y), truth, 1e-6);
  }
}

TEST(WorldGeometryTest, GivenSlopeWhenQueriedAnywhereThenHeightAndTiltedRangeAreExact) {
  WorldSpec spec = Corridor();
  spec.ground_height_m = 0.25;
  spec.terrain.slopes.push_back({0.2, 30.0, Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(-1e9, 1e9)});
  const CollisionWorld world(spec);
  const Eigen::Vector2d uphill(std::cos(kPi / 6.0), std::sin(kPi / 6.0));
  RandomStream random(8, 0, "test");
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector2d p(random.Uniform(0.0, 28.0), random.Uniform(-3.5, 3.5));
    const double truth = 0.25 + 0.2 * (p - Eigen::Vector2d(1.0, -1.0)).dot(uphill);
    EXPECT_NEAR(Exact(world, p.x(), p.y()), truth, 1e-6);
    EXPECT_NEAR(world.SurfaceHeightAt(p.x(), p.y()), truth, 1e-6);
  }
  // A ray tilted 30 degrees in the downhill direction from 2 m above the plane:
  // the ground falls g r sin(t) along the way, so r cos(t) = 2 + g r sin(t).
  const double tilt = kPi / 6.0;
  Ray ray;
  const Eigen::Vector2d start(10.0, 0.0);
  ray.origin_m = Eigen::Vector3d(start.x(), start.y(), world.SurfaceHeightAt(start.x(), start.y()) + 2.0);
  ray.direction = Eigen::Vector3d(-uphill.x() * std::sin(tilt), -uphill.y() * std::sin(tilt), -std::cos(tilt));
  const RayHit hit = world.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 2.0 / (std::cos(tilt) - 0.2 * std::sin(tilt)), 1e-6);
}

TEST(WorldGeometryTest, GivenBoxOnSlopeThenItSitsOnTheLowestPointAndItsTopIsExact) {
  WorldSpec spec = Corridor();
  spec.terrain.slopes.push_back({0.1, 0.0, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-1e9, 1e9)});
  spec.boxes.push_back({Eigen::Vector2d(5.0, 0.0), Eigen::Vector3d(1.0, 0.8, 0.5), 0.0});
  const CollisionWorld world(spec);
  // The footprint runs x in [4.5, 5.5]; the lowest terrain is 0.45 m.
  EXPECT_NEAR(world.geometry().obstacles[0].base_z_m, 0.45, 1e-9);
  EXPECT_NEAR(Exact(world, 5.2, 0.1), 0.95, 1e-6);
  EXPECT_NEAR(world.SurfaceHeightAt(5.2, 0.1), 0.95, 1e-12);
  EXPECT_NEAR(Exact(world, 5.6, 0.1), 0.56, 1e-6);
}

TEST(WorldGeometryTest, GivenRoughTerrainThenHeightAtMatchesBulletsTriangulation) {
  const CollisionWorld world(RoughWorld(3));
  const HeightGrid& grid = world.geometry().terrain;
  RandomStream random(9, 0, "test");
  for (int n = 0; n < 2000; ++n) {
    const double x = random.Uniform(-1.9, 29.9);
    const double y = random.Uniform(-3.9, 3.9);
    const double surface = world.SurfaceHeightAt(x, y);
    if (surface > grid.HeightAt(x, y)) continue;  // under an obstacle top
    // 1e-6: Bullet accepts hits ~1e-5 m outside a 0.1 m triangle's edge, on
    // the neighbouring triangle's plane extended.
    EXPECT_NEAR(Exact(world, x, y), grid.HeightAt(x, y), 1e-6) << x << ", " << y;
  }
}

TEST(WorldGeometryTest, GivenCylinderThenRaysMeetTheExactPrism) {
  WorldSpec spec = Corridor();
  spec.cylinders.push_back({Eigen::Vector2d(6.0, 1.0), 0.2, 1.5, 16});
  const CollisionWorld world(spec);
  EXPECT_NEAR(Exact(world, 6.05, 1.02), 1.5, 1e-9);
  // Horizontal ray at a face centre (faces are centred at angles (k + 1/2) 2 pi / 16):
  // the face lies at the apothem r cos(pi / 16).
  const double angle = kPi / 16.0;
  Ray ray;
  ray.direction = -Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
  ray.origin_m = Eigen::Vector3d(6.0, 1.0, 0.7) - 3.0 * ray.direction;
  const RayHit hit = world.CastRay(ray);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range_m, 3.0 - 0.2 * std::cos(kPi / 16.0), 1e-9);
}

TEST(WorldGeometryTest, GivenBoxAboveGroundThenClosestDistanceIsTheGap) {
  WorldSpec spec = Corridor();
  spec.boxes.push_back({Eigen::Vector2d(5.0, 0.0), Eigen::Vector3d(1.0, 1.0, 0.5), 0.0});
  const CollisionWorld flat(spec);
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d half(0.3, 0.3, 0.05);
  EXPECT_NEAR(flat.ClosestDistance(Eigen::Vector3d(0.0, 0.0, 1.05), level, half, 5.0), 1.0, 1e-9);
  EXPECT_NEAR(flat.ClosestDistance(Eigen::Vector3d(5.0, 0.0, 0.85), level, half, 5.0), 0.3, 1e-6);
  EXPECT_NEAR(flat.ClosestDistance(Eigen::Vector3d(5.9, 0.0, 0.3), level, half, 5.0), 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(flat.ClosestDistance(Eigen::Vector3d(0.0, 0.0, 9.0), level, half, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(flat.ClosestDistance(Eigen::Vector3d(5.0, 0.0, 0.5), level, half, 2.0), 0.0);

  WorldSpec sloped = Corridor();
  sloped.terrain.slopes.push_back({0.5, 0.0, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(-1e9, 1e9)});
  const CollisionWorld slope(sloped);
  // Plane z = x / 2; the box's lowest downhill-facing corner is (x - 0.3, z - 0.05)
  // relative to its centre: distance = (z - x/2 - 0.05 + 0.15) / sqrt(1.25).
  const Eigen::Vector3d center(10.0, 0.0, 6.0);
  EXPECT_NEAR(slope.ClosestDistance(center, level, half, 5.0), (6.0 - 5.0 - 0.05 - 0.15) / std::sqrt(1.25), 1e-6);
}

TEST(WorldGeometryTest, GivenSameSpecAndSeedThenSameHashOnEveryThreadAndRun) {
  const std::uint64_t reference = WorldContentHash(*BuildWorldGeometry(RoughWorld(11), WorldKey(RoughWorld(11), 0, 0)));
  std::vector<std::uint64_t> hashes(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < hashes.size(); ++t) {
    threads.emplace_back([&hashes, t] {
      const WorldSpec spec = RoughWorld(11);
      hashes[t] = WorldContentHash(*BuildWorldGeometry(spec, WorldKey(spec, 0, 0)));
    });
  }
  for (auto& thread : threads) thread.join();
  for (const std::uint64_t hash : hashes) EXPECT_EQ(hash, reference);
  const WorldSpec other = RoughWorld(12);
  EXPECT_NE(WorldContentHash(*BuildWorldGeometry(other, WorldKey(other, 0, 0))), reference);
}

// One pinned world content hash, so that a change of the terrain layers,
// the gradient noise, the random placements or the math library across
// builds and platforms is seen (the test above compares builds of one
// binary). If the world generation is changed on purpose, replace the
// constant with the printed hash and say why in the commit.
TEST(WorldGeometryTest, GivenTheRoughWorldOfSeedElevenThenItsContentHashIsThePinnedOne) {
  // The GCC and the Clang builds generate this world differently in its last
  // bits (the physics-trace pin of the determinism suite agrees across them):
  // the world is pinned per compiler, so a change within either build, or of
  // the difference between them, is seen.
#if defined(__clang__)
  constexpr std::uint64_t kPinnedRoughWorldHash = 0x8D72D87D0752D7B3ULL;
#else
  constexpr std::uint64_t kPinnedRoughWorldHash = 0xB1ECDE7106C9F1E6ULL;
#endif
  const WorldSpec spec = RoughWorld(11);
  const std::uint64_t hash = WorldContentHash(*BuildWorldGeometry(spec, WorldKey(spec, 0, 0)));
  EXPECT_EQ(FormatContentHash(hash), FormatContentHash(kPinnedRoughWorldHash));
}

TEST(WorldGeometryTest, GivenSeedPerFlightThenFlightsGetDifferentWorlds) {
  WorldSpec spec = RoughWorld(0);
  spec.seed_per_flight = true;
  EXPECT_NE(WorldKey(spec, 5, 0), WorldKey(spec, 5, 1));
  EXPECT_EQ(WorldKey(spec, 5, 1), StreamKey(5, 1, "world"));
  spec.seed_per_flight = false;
  EXPECT_EQ(WorldKey(spec, 5, 0), WorldKey(spec, 6, 1));
}

TEST(WorldGeometryTest, GivenRandomObstaclesThenTheyAreApartClearOfThePadAndOnTheTerrain) {
  const WorldSpec spec = RoughWorld(4);
  const auto world = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  // 40 + 30 per 100 m over 32 m.
  EXPECT_EQ(world->summary.random_obstacles_requested, 13u + 10u);
  EXPECT_GE(world->summary.random_obstacles_placed, 20u);
  ASSERT_EQ(world->obstacles.size(), world->summary.random_obstacles_placed);
  for (std::size_t a = 0; a < world->obstacles.size(); ++a) {
    const Prism& prism = world->obstacles[a];
    EXPECT_GT((prism.center_xy_m - spec.start_pad_xy_m).norm(), spec.start_pad_radius_m + prism.bounding_radius_m);
    for (std::size_t b = a + 1; b < world->obstacles.size(); ++b) {
      const Prism& other = world->obstacles[b];
      EXPECT_GT((prism.center_xy_m - other.center_xy_m).norm(), prism.bounding_radius_m + other.bounding_radius_m);
    }
    // Sitting on the terrain: no terrain point of the footprint is below the base.
    for (const auto& p : prism.polygon_xy_m) {
      EXPECT_GE(world->terrain.HeightAt(p.x(), p.y()), prism.base_z_m - 1e-12);
    }
    EXPECT_LE(world->terrain.HeightAt(prism.center_xy_m.x(), prism.center_xy_m.y()), prism.top_z_m);
  }
}

TEST(WorldGeometryTest, GivenBadParametersThenErrorsNameThePathAndTheAcceptedRange) {
  WorldSpec spec = Corridor();
  spec.terrain.resolution_m = -0.1;
  spec.terrain.fbm.push_back({0.5, 10.0, 0, 0.5, 2.0});
  spec.random_obstacles.push_back(RandomObstacles{});
  spec.random_obstacles[0].size_min_m.x() = 0.0;
  const FieldErrors errors = spec.Validate();
  auto message = [&](const std::string& path) {
    for (const auto& error : errors) {
      if (error.path == path) return error.message;
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("terrain/resolution_m"), "expected a number in [0.01, 10], found -0.1");
  EXPECT_EQ(message("terrain/fbm/0/octaves"), "expected an integer in [1, 16], found 0");
  EXPECT_EQ(message("random_obstacles/0/size_min_m/0"), "expected a finite number > 0, found 0");

  WorldSpec huge = Corridor();
  huge.x_range_m = Eigen::Vector2d(0.0, 1000.0);
  huge.y_range_m = Eigen::Vector2d(0.0, 200.0);
  huge.terrain.resolution_m = 0.04;
  huge.octomap_resolution_m = 0.1;
  const FieldErrors too_large = huge.Validate();
  ASSERT_EQ(too_large.size(), 1u);
  EXPECT_EQ(too_large[0].path, "terrain/resolution_m");
  // (1000 / 0.04 + 2) (200 / 0.04 + 2) = 25002 * 5002 nodes, against limits::kMaxTerrainNodes.
  EXPECT_NE(too_large[0].message.find("nodes (coarsen or shrink): 125060004; the limit is 16000000"), std::string::npos)
      << too_large[0].message;
}

/// The terrain's definition (world_spec.h): ground + sum over layers and
/// octaves of a_o n(x f_o, y f_o) (fBm) and a_o (1 - |n|)^2 (ridged), n =
/// GradientNoise with one seed per octave, added in that order.
TEST(WorldGeometryTest, GivenNoiseLayersThenEveryNodeIsTheirSumOfGradientNoiseBitForBit) {
  WorldSpec spec;
  spec.x_range_m = Eigen::Vector2d(-37.3, 41.9);  // nodes on both sides of lattice lines and of x = 0
  spec.y_range_m = Eigen::Vector2d(-6.1, 5.2);
  spec.ground_height_m = 0.7;
  spec.terrain.resolution_m = 0.13;
  spec.terrain.fbm.push_back({1.0, 12.0, 4, 0.5, 2.0});
  spec.terrain.fbm.push_back({0.3, 0.9, 2, 0.6, 2.7});  // cells shorter than a few nodes
  spec.terrain.ridged.push_back({0.2, 4.0, 3, 0.5, 1.9});
  ASSERT_TRUE(spec.Validate().empty());
  const std::uint64_t key = WorldKey(spec, 5, 0);
  const auto world = BuildWorldGeometry(spec, key);
  const HeightGrid& grid = world->terrain;
  const double h = spec.terrain.resolution_m;
  long compared = 0;
  for (int j = 0; j < grid.ny(); j += 3) {
    for (int i = 0; i < grid.nx(); ++i) {
      const double x = spec.x_range_m[0] + i * h;
      const double y = spec.y_range_m[0] + j * h;
      double sum = 0.0;
      for (std::size_t l = 0; l < spec.terrain.fbm.size(); ++l) {
        const NoiseLayer& layer = spec.terrain.fbm[l];
        const std::uint64_t seed = StreamKey(key, l, "world.terrain.fbm");
        double frequency = 1.0 / layer.base_wavelength_m;
        double amplitude = layer.amplitude_m;
        for (int o = 0; o < layer.octaves; ++o) {
          sum += amplitude * GradientNoise(x * frequency, y * frequency, seed + static_cast<std::uint64_t>(o));
          frequency *= layer.lacunarity;
          amplitude *= layer.persistence;
        }
      }
      for (std::size_t l = 0; l < spec.terrain.ridged.size(); ++l) {
        const NoiseLayer& layer = spec.terrain.ridged[l];
        const std::uint64_t seed = StreamKey(key, l, "world.terrain.ridged");
        double frequency = 1.0 / layer.base_wavelength_m;
        double amplitude = layer.amplitude_m;
        for (int o = 0; o < layer.octaves; ++o) {
          const double ridge =
              1.0 - std::abs(GradientNoise(x * frequency, y * frequency, seed + static_cast<std::uint64_t>(o)));
          sum += amplitude * ridge * ridge;
          frequency *= layer.lacunarity;
          amplitude *= layer.persistence;
        }
      }
      ASSERT_EQ(grid.Node(i, j), spec.ground_height_m + sum) << "node (" << i << ", " << j << ")";
      ++compared;
    }
  }
  EXPECT_GT(compared, 15'000);
}

TEST(WorldGeometryTest, GradientNoiseIsZeroOnLatticeAndBounded) {
  double largest = 0.0;
  RandomStream random(10, 0, "test");
  for (int n = 0; n < 10000; ++n) {
    largest = std::max(largest, std::abs(GradientNoise(random.Uniform(-50, 50), random.Uniform(-50, 50), 3)));
  }
  EXPECT_LE(largest, 1.0);
  EXPECT_GT(largest, 0.5);
  EXPECT_EQ(GradientNoise(3.0, -7.0, 3), 0.0);
}

TEST(WorldGeometryTest, GivenABuildRegionThenItsNodesAreTheWholeExtentsBitForBitAndNothingElseIsBuilt) {
  // Given the rough world and a region not aligned with its 0.1 m grid. When
  // only the region is built, then the grid is the extent's own lattice
  // clipped to the smallest window of nodes holding the region, and every
  // node equals the whole-extent build's node bit for bit.
  const WorldSpec spec = RoughWorld(11);
  const auto whole = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  const BuildRegion region{{5.03, -1.27}, {17.41, 2.2}};
  const auto part = BuildWorldGeometry(spec, WorldKey(spec, 0, 0), &region);
  const HeightGrid& a = whole->terrain;
  const HeightGrid& b = part->terrain;
  const int i0 = 70;  // x = -2 + 7.0 is the last node at or below 5.03
  const int j0 = 27;  // y = -4 + 2.7 = -1.3
  EXPECT_NEAR(b.origin_xy_m().x(), 5.0, 1e-12);
  EXPECT_NEAR(b.origin_xy_m().y(), -1.3, 1e-12);
  EXPECT_EQ(b.nx(), 126);  // through x = 17.5, the first node at or above 17.41
  EXPECT_EQ(b.ny(), 36);   // through y = 2.2 exactly
  for (int j = 0; j < b.ny(); ++j) {
    for (int i = 0; i < b.nx(); ++i) ASSERT_EQ(b.Node(i, j), a.Node(i0 + i, j0 + j)) << i << ", " << j;
  }
  // Surface heights agree inside the region (to the rounding of the grid's origin).
  RandomStream random(12, 0, "test");
  for (int n = 0; n < 2000; ++n) {
    const double x = random.Uniform(region.low_m.x(), region.high_m.x());
    const double y = random.Uniform(region.low_m.y(), region.high_m.y());
    ASSERT_NEAR(part->SurfaceHeightAt(x, y), whole->SurfaceHeightAt(x, y), 1e-12) << x << ", " << y;
  }
  // Obstacles: those meeting the built rectangle are kept with the same
  // footprint; the others are counted, not built.
  std::size_t meeting = 0;
  for (const Prism& prism : whole->obstacles) {
    bool meets = false;
    for (const Prism& kept : part->obstacles) meets = meets || kept.polygon_xy_m == prism.polygon_xy_m;
    const bool inside = prism.center_xy_m.x() > 6.0 && prism.center_xy_m.x() < 16.0 && prism.center_xy_m.y() > -0.3 &&
                        prism.center_xy_m.y() < 1.2;
    if (inside) {
      EXPECT_TRUE(meets) << prism.center_xy_m.transpose();
    }
    meeting += meets ? 1 : 0;
  }
  EXPECT_EQ(meeting, part->obstacles.size());
  EXPECT_GT(part->summary.obstacles_outside_build, 0U);
  EXPECT_EQ(part->obstacles.size() + part->summary.obstacles_outside_build, whole->obstacles.size());
  // And the rangefinder's map of the part sees what the whole one sees there:
  // rays from 3 m tilted up to 0.3 rad reach at most (3 + 1.2) tan 0.3 = 1.3 m
  // sideways (terrain at most 1.2 m deep below z = 0), inside the region.
  const OccupancyMap whole_map(whole);
  const OccupancyMap part_map(part);
  for (int n = 0; n < 2000; ++n) {
    Ray ray;
    ray.origin_m = Eigen::Vector3d(random.Uniform(7.0, 15.0), random.Uniform(0.0, 0.8), 3.0);
    const double tilt = random.Uniform(0.0, 0.3);
    const double azimuth = random.Uniform(0.0, 2.0 * kPi);
    ray.direction =
        Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), -std::cos(tilt));
    ray.max_range_m = 10.0;
    const RayHit expected = whole_map.CastRay(ray);
    const RayHit got = part_map.CastRay(ray);
    ASSERT_EQ(got.hit, expected.hit);
    if (expected.hit) {
      ASSERT_NEAR(got.range_m, expected.range_m, 1e-9);
    }
  }
}

TEST(WorldGeometryTest, GivenARegionBeyondTheExtentThenOnlyTheExtentIsBuilt) {
  const WorldSpec spec = RoughWorld(3);
  const auto whole = BuildWorldGeometry(spec, WorldKey(spec, 0, 0));
  const BuildRegion wider{{-50.0, -50.0}, {50.0, 50.0}};
  const auto part = BuildWorldGeometry(spec, WorldKey(spec, 0, 0), &wider);
  EXPECT_EQ(part->terrain.nx(), whole->terrain.nx());
  EXPECT_EQ(part->terrain.ny(), whole->terrain.ny());
  EXPECT_EQ(part->terrain.heights(), whole->terrain.heights());
  EXPECT_EQ(WorldContentHash(*part), WorldContentHash(*whole));
  EXPECT_EQ(part->summary.obstacles_outside_build, 0U);
}

}  // namespace
}  // namespace ridgeline::world
