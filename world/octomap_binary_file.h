#pragma once
/// @file
/// Checking an OctoMap binary (.bt) file before OctoMap reads it.
///
/// OctoMap's reader trusts its input: it recurses on every "has children"
/// code with no depth limit and reads past the end of the data without
/// noticing, so a truncated or hostile file overflows the stack or builds
/// nodes deeper than the tree's 16 levels (out-of-bounds key arithmetic
/// later). These checks make every file OctoMap is given one it reads safely.

#include <cstddef>
#include <string>

namespace ridgeline::world {

/// Tree depth of octomap::OcTree (keys of 16 bits per axis).
inline constexpr int kOctomapTreeDepth = 16;
/// Accepted voxel edge of a loaded .bt [m].
inline constexpr double kOctomapMinResolution_m = 0.001;
inline constexpr double kOctomapMaxResolution_m = 10.0;

/// A .bt file that passed ReadCheckedOctomapBinary.
struct CheckedOctomapBinary {
  std::string bytes;            ///< The whole file.
  double resolution_m = 0.0;    ///< The header's "res": voxel edge [m].
  std::size_t data_offset = 0;  ///< Offset of the node stream (after the "data" line) in bytes.
};

/// Reads the .bt file at `path` and checks it: the header line
/// "# Octomap OcTree binary file", then only comment lines ("#..."),
/// "id OcTree", "size N" (N >= 1), "res R" (R in [kOctomapMinResolution_m,
/// kOctomapMaxResolution_m]) and "data"; then a node stream (2 bytes per
/// inner node, 2 bits per child) that ends exactly at the end of the file,
/// is no deeper than kOctomapTreeDepth and holds exactly N nodes.
/// @return the file's bytes, its voxel edge and where its node stream starts,
/// for octomap::OcTree::readBinaryData (which, unlike readBinary, prints nothing).
/// @throws std::runtime_error "OctoMap <path>: <what is wrong>".
CheckedOctomapBinary ReadCheckedOctomapBinary(const std::string& path);

}  // namespace ridgeline::world
