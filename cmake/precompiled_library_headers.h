// The standard and third-party headers most library and command-line units
// include, precompiled once per target when RIDGELINE_PRECOMPILE_HEADERS is on
// (the sanitizer presets). The release build compiles every unit without it,
// so a unit that relies on this header for an include it lacks still fails
// there.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

// Only the targets that link Eigen (every one but core's) have it on their include path.
#if __has_include(<Eigen/Core>)
#include <Eigen/Core>
#include <Eigen/Geometry>
#endif
