#include "world/octomap_binary_file.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ridgeline::world {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw std::runtime_error("OctoMap " + path + ": " + message);
}

/// Walks the node stream as OctoMap's readBinaryNode does, without building it.
class NodeStreamCheck {
 public:
  NodeStreamCheck(const std::string& path, const std::string& bytes, std::size_t offset)
      : path_(path), bytes_(bytes), offset_(offset) {}

  /// Checks the node at `depth` (root: 0) and its subtree; counts its children.
  void Node(int depth) {
    if (offset_ + 2 > bytes_.size()) Fail(path_, "node data ends inside a node (truncated file)");
    const auto first = static_cast<unsigned char>(bytes_[offset_]);
    const auto second = static_cast<unsigned char>(bytes_[offset_ + 1]);
    offset_ += 2;
    // Children 0-3 in `first`, 4-7 in `second`, two bits each (low bit first):
    // 00 none, 10 (low bit set) free leaf, 01 occupied leaf, 11 inner node.
    bool inner[8] = {};
    for (int child = 0; child < 8; ++child) {
      const unsigned code = ((child < 4 ? first : second) >> (2 * (child % 4))) & 3u;
      if (code == 0u) continue;
      ++nodes_;
      inner[child] = code == 3u;
      if (inner[child] && depth + 1 >= kOctomapTreeDepth) {
        Fail(path_, "node data deeper than the tree's " + std::to_string(kOctomapTreeDepth) + " levels");
      }
    }
    for (int child = 0; child < 8; ++child) {
      if (inner[child]) Node(depth + 1);
    }
  }
  std::size_t offset() const { return offset_; }
  std::uint64_t nodes() const { return nodes_; }

 private:
  const std::string& path_;
  const std::string& bytes_;
  std::size_t offset_;
  std::uint64_t nodes_ = 1;  // the root
};

}  // namespace

CheckedOctomapBinary ReadCheckedOctomapBinary(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) Fail(path, "cannot open for reading");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  std::string bytes = buffer.str();  // not const: returned by move

  std::size_t offset = 0;
  auto next_line = [&](std::string* line) {
    const std::size_t end = bytes.find('\n', offset);
    if (end == std::string::npos) Fail(path, "header ends before its \"data\" line");
    *line = bytes.substr(offset, end - offset);
    offset = end + 1;
  };
  std::string line;
  next_line(&line);
  if (line != "# Octomap OcTree binary file") {
    Fail(path, "not a binary OctoMap: the first line is not \"# Octomap OcTree binary file\"");
  }
  bool have_id = false;
  bool have_size = false;
  bool have_resolution = false;
  unsigned long long size = 0;
  double resolution = 0.0;
  for (;;) {
    next_line(&line);
    if (line.empty() || line[0] == '#') continue;
    if (line == "data") break;
    const std::size_t space = line.find(' ');
    const std::string keyword = line.substr(0, space);
    const std::string value = space == std::string::npos ? std::string() : line.substr(space + 1);
    if (keyword == "id") {
      if (value != "OcTree") Fail(path, "tree type \"" + value.substr(0, 40) + "\" (expected OcTree)");
      have_id = true;
    } else if (keyword == "size") {
      char* end = nullptr;
      errno = 0;
      size = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || value[0] == '-' || *end != '\0' || errno != 0 || size < 1) {
        Fail(path, "\"size " + value.substr(0, 40) + "\" (expected a node count of at least 1)");
      }
      have_size = true;
    } else if (keyword == "res") {
      char* end = nullptr;
      resolution = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(resolution) || resolution < kOctomapMinResolution_m ||
          resolution > kOctomapMaxResolution_m) {
        Fail(path, "\"res " + value.substr(0, 40) + "\" (expected a voxel edge in [" +
                       std::to_string(kOctomapMinResolution_m) + ", " + std::to_string(kOctomapMaxResolution_m) +
                       "] m)");
      }
      have_resolution = true;
    } else {
      Fail(path, "unexpected header line \"" + line.substr(0, 40) + "\" (expected id, size, res or data)");
    }
  }
  if (!have_id || !have_size || !have_resolution) Fail(path, "header lacks one of its id, size and res lines");
  NodeStreamCheck check(path, bytes, offset);
  check.Node(0);
  if (check.offset() != bytes.size()) {
    Fail(path, std::to_string(bytes.size() - check.offset()) + " bytes after the end of the node data");
  }
  if (check.nodes() != size) {
    Fail(path, "header says " + std::to_string(size) + " nodes, the data holds " + std::to_string(check.nodes()));
  }
  CheckedOctomapBinary checked;
  checked.resolution_m = resolution;
  checked.data_offset = offset;
  checked.bytes = std::move(bytes);
  return checked;
}

}  // namespace ridgeline::world
