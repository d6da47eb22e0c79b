#pragma once
/// @file
/// Checking an OctoMap binary (.bt) file before OctoMap reads it.
///
/// OctoMap's reader trusts its input: it recurses on every "has children"
/// code with no depth limit and reads past the end of the data without
/// noticing, so a truncated or hostile file overflows the stack or builds
/// nodes deeper than the tree's 16 levels (out-of-bounds key arithmetic
/// later). These checks make every file OctoMap is given one it reads safely.

#include <string>

namespace ridgeline::world {

/// Tree depth of octomap::OcTree (keys of 16 bits per axis).
inline constexpr int kOctomapTreeDepth = 16;
/// Accepted voxel edge of a loaded .bt [m].
inline constexpr double kOctomapMinResolution_m = 0.001;
inline constexpr double kOctomapMaxResolution_m = 10.0;

/// Reads the .bt file at `path` and checks it: the header line
/// "# Octomap OcTree binary file", then only comment lines ("#..."),
/// "id OcTree", "size N" (N >= 1), "res R" (R in [kOctomapMinResolution_m,
/// kOctomapMaxResolution_m]) and "data"; then a node stream (2 bytes per
/// inner node, 2 bits per child) that ends exactly at the end of the file,
/// is no deeper than kOctomapTreeDepth and holds exactly N nodes.
/// @return the file's bytes, for octomap::OcTree::readBinary(std::istream&).
/// @throws std::runtime_error "OctoMap <path>: <what is wrong>".
std::string ReadCheckedOctomapBinary(const std::string& path);

}  // namespace ridgeline::world
