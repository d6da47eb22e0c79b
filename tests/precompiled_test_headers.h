// The headers most test files include, precompiled once per test executable
// when RIDGELINE_PRECOMPILE_HEADERS is on (the sanitizer presets). The
// release build compiles every test file without it, so a test file that
// relies on this header for an include it lacks still fails there.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

// Only the test executables that link Eigen (every one but core_tests) have it on their include path.
#if __has_include(<Eigen/Core>)
#include <Eigen/Core>
#include <Eigen/Geometry>
#endif
