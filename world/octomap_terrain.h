#pragma once
/// @file
/// A scanned environment (OctoMap .bt) as terrain: its top surface.

#include "world/world_geometry.h"

namespace ridgeline::world {

/// Sets every node of `grid` to the top of the highest occupied voxel of
/// terrain.octomap_file in the node's column (plus the grid's current
/// height, i.e. ground_height_m and any other layers). The world is thereby
/// the scan's 2.5-D top surface: overhangs are filled down to the ground.
/// @throws std::runtime_error naming the file when it is missing, not a
/// valid .bt, or has a column under the corridor with no occupied voxel.
void AddOctomapLayer(const TerrainSpec& terrain, HeightGrid* grid);

}  // namespace ridgeline::world
