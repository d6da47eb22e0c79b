#pragma once
/// @file
/// The stated limits on everything a scenario or world spec can make large,
/// read by every Validate() that enforces them and listed in
/// docs/campaign-spec.md ("Limits"); the campaign's own (flights, variants,
/// dispersions) are in campaigns/campaign_limits.h. A spec beyond a limit is refused (exit 65) with the JSON path,
/// the value, what it implies and the limit; nothing is allocated first.
///
/// The limits bound memory and time per flight and per campaign on one node
/// (a few GiB, hours); they are far above every shipped campaign.

namespace ridgeline::limits {

/// Flight length (mission.duration_s) [s].
inline constexpr double kMaxDurationS = 3600.0;
/// Physics rate (vehicle.integration_rate_hz) [Hz].
inline constexpr double kMaxIntegrationRateHz = 100'000.0;
/// Physics steps of one flight, duration_s * integration_rate_hz [-]
/// (1 h at 10 kHz; the default 20 s at 1 kHz is 2e4).
inline constexpr double kMaxStepsPerFlight = 3.6e7;
/// Side of the corridor, each of world.x_range_m and world.y_range_m [m].
inline constexpr double kMaxWorldExtentM = 20'000.0;
/// OctoMap voxel columns, extent_x * extent_y / octomap_resolution_m^2 [-].
inline constexpr double kMaxVoxelColumns = 4.0e7;
/// Heightfield nodes, (extent_x / terrain.resolution_m + 2)(extent_y / ... + 2)
/// [-]: 1.6e7 nodes are 128 MiB of heights plus 64 MiB of per-cell bounds.
inline constexpr double kMaxTerrainNodes = 1.6e7;
/// OctoMap keys reach +-32768 voxels from the origin; corridor and ceiling
/// must stay inside this many voxels [-].
inline constexpr double kMaxVoxelsFromOrigin = 32'000.0;
/// Terrain layers over all kinds (fbm, ridged, sinusoids, slopes, steps, ditches) [-].
inline constexpr int kMaxTerrainLayers = 64;
/// Octaves of one noise layer [-].
inline constexpr int kMaxNoiseOctaves = 16;
/// Listed obstacles over boxes, walls and cylinders [-].
inline constexpr int kMaxListedObstacles = 10'000;
/// Random obstacle sets (world.random_obstacles) [-].
inline constexpr int kMaxRandomObstacleSets = 64;
/// Expected random obstacles of one world, sum of per_100m * along length / 100 m [-].
inline constexpr double kMaxRandomObstacles = 100'000.0;
/// Rays of the rangefinder's cone ring per sample (sensors.rangefinder.beam_ring_rays);
/// one more ray is the axis [-].
inline constexpr int kMaxRingRays = 16;
/// Scheduled gusts (wind.gusts) [-].
inline constexpr int kMaxGusts = 1'000;
/// Scheduled windows of one sensor fault (…/windows_s) [-].
inline constexpr int kMaxFaultWindows = 1'000;
/// Size of a spec file (campaign or world spec) [bytes].
inline constexpr long long kMaxSpecFileBytes = 16LL << 20;

}  // namespace ridgeline::limits
