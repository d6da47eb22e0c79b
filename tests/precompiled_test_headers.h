// The headers most test files include, precompiled once per test executable
// when RIDGELINE_PRECOMPILE_HEADERS is on (the sanitizer presets): GoogleTest
// and the libraries' set. The release build compiles every test file without
// it, so a test file that relies on this header for an include it lacks
// still fails there.
#pragma once

#include <gtest/gtest.h>

#include "cmake/precompiled_library_headers.h"
