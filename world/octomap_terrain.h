#pragma once
/// @file
/// A scanned environment (OctoMap .bt) as terrain: its top surface, holes filled.

#include <cstddef>

#include "world/world_geometry.h"

namespace ridgeline::world {

/// Sets every node of `grid` to the top of the highest occupied voxel of
/// terrain.octomap_file in the node's column (plus the grid's current
/// height, i.e. ground_height_m and any other layers). The world is thereby
/// the scan's 2.5-D top surface: overhangs are filled down to the ground.
///
/// Holes: a node whose column holds no occupied voxel takes the top of the
/// nearest node that has one (Euclidean distance between node positions;
/// exact, by the Felzenszwalb-Huttenlocher distance transform), provided it
/// lies within terrain.octomap_fill_radius_m and at most
/// terrain.octomap_max_hole_fraction of all nodes are holes.
/// @return the number of nodes filled.
/// @throws std::runtime_error naming the file when it is missing, not a
/// valid .bt, has more holes under the corridor than the fraction allows
/// (naming the fraction and the spec field), or a hole farther than the
/// fill radius from any covered node (the scan does not cover the corridor).
std::size_t AddOctomapLayer(const TerrainSpec& terrain, HeightGrid* grid);

}  // namespace ridgeline::world
