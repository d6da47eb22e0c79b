#include "world/octomap_binary_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "world/occupancy_map.h"

namespace ridgeline::world {
namespace {

// Inputs OctoMap's own reader does not survive (OctoMap 1.9 readBinaryNode:
// no depth limit, no end-of-stream check), and their neighbours. Node stream:
// 2 bytes per node read, 2 bits per child (low bit first): 1 free leaf,
// 2 occupied leaf, 3 inner.

std::string Header(const std::string& size, const std::string& resolution = "0.1") {
  return "# Octomap OcTree binary file\n# comment\n#\nid OcTree\nsize " + size + "\nres " + resolution + "\ndata\n";
}

/// `inner_levels` nodes (the root first) whose child 0 is inner, then that
/// last child: a node of 8 occupied leaves, at depth `inner_levels`.
std::string Chain(int inner_levels) {
  std::string stream;
  for (int level = 0; level < inner_levels; ++level) stream += std::string{'\x03', '\x00'};
  return stream + std::string{'\xAA', '\xAA'};
}

std::string Write(const std::string& name, const std::string& bytes) {
  const auto path =
      std::filesystem::temp_directory_path() / ("ridgeline_bt_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

std::string Refusal(const std::string& path) {
  try {
    ReadCheckedOctomapBinary(path);
  } catch (const std::runtime_error& error) {
    std::filesystem::remove(path);
    return error.what();
  }
  std::filesystem::remove(path);
  return "";
}

TEST(OctomapBinaryFileTest, GivenAWellFormedTreeThenOctomapReadsTheSameNodeCount) {
  // Given the root and 14 inner nodes below it, then a node at depth 15 with
  // 8 occupied leaves at depth 16: 15 + 1 + 8 = 24 nodes (counted by hand).
  const std::string path = Write("good.bt", Header("24") + Chain(15));
  // When it is checked and loaded, then OctoMap finds those 8 occupied voxels.
  EXPECT_EQ(Refusal(Write("good_copy.bt", Header("24") + Chain(15))), "");
  const auto map = OccupancyMap::FromFile(path);
  EXPECT_EQ(map->summary().occupied_voxels, 8u);
  EXPECT_DOUBLE_EQ(map->summary().resolution_m, 0.1);
  std::filesystem::remove(path);
}

TEST(OctomapBinaryFileTest, GivenATreeDeeperThanSixteenLevelsThenRefusedBeforeOctomapRecurses) {
  // One more inner level puts leaves at depth 17: OctoMap would build them and overflow its keys.
  const std::string message = Refusal(Write("deep.bt", Header("25") + Chain(16)));
  EXPECT_NE(message.find("deeper than the tree's 16 levels"), std::string::npos) << message;
  EXPECT_NE(message.find("deep.bt"), std::string::npos) << message;
}

TEST(OctomapBinaryFileTest, GivenATruncatedNodeStreamThenRefusedNamingTheFile) {
  // OctoMap reads past the end without noticing (uninitialised child codes).
  std::string stream = Chain(15);
  stream.resize(stream.size() - 3);
  const std::string message = Refusal(Write("truncated.bt", Header("24") + stream));
  EXPECT_NE(message.find("truncated.bt: node data ends inside a node"), std::string::npos) << message;
}

TEST(OctomapBinaryFileTest, GivenHeaderSizeOrResolutionThatDoNotMatchTheDataThenRefused) {
  EXPECT_NE(Refusal(Write("size.bt", Header("23") + Chain(15))).find("header says 23 nodes, the data holds 24"),
            std::string::npos);
  EXPECT_NE(Refusal(Write("zero.bt", Header("0") + Chain(15))).find("\"size 0\""), std::string::npos);
  EXPECT_NE(Refusal(Write("nan.bt", Header("24", "nan") + Chain(15))).find("\"res nan\""), std::string::npos);
  EXPECT_NE(Refusal(Write("tiny.bt", Header("24", "0") + Chain(15))).find("expected a voxel edge in"),
            std::string::npos);
  EXPECT_NE(Refusal(Write("trailing.bt", Header("24") + Chain(15) + "x")).find("1 bytes after the end"),
            std::string::npos);
  EXPECT_NE(Refusal(Write("magic.bt", "# Octomap OcTree file\n" + Chain(1))).find("the first line is not"),
            std::string::npos);
  EXPECT_NE(Refusal(Write("noheader.bt", std::string("# Octomap OcTree binary file\nid OcTree\n"))).find("header ends"),
            std::string::npos);
}

}  // namespace
}  // namespace ridgeline::world
