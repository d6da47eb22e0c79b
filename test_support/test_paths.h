#pragma once
// Locations baked in by tests/CMakeLists.txt.
#include <string>

namespace ridgeline::test {
inline std::string SourcePath(const std::string& relative) {
  return std::string(RIDGELINE_SOURCE_DIR) + "/" + relative;
}
inline std::string RidgelineBinary() { return RIDGELINE_BINARY; }
}  // namespace ridgeline::test
