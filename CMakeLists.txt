cmake_minimum_required(VERSION 3.25)
project(Ridgeline VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Terrain-following quadrotor simulator and Monte-Carlo evaluation harness")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RidgelineWarnings)
include(RidgelineDependencies)
include(RidgelineVersion)

option(RIDGELINE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RIDGELINE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(RIDGELINE_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang only; see the asan preset)" OFF)
option(RIDGELINE_PRECOMPILE_HEADERS "Precompile cmake/precompiled_library_headers.h per library and the ridgeline program, tests/precompiled_test_headers.h per test executable (the sanitizer presets; the release build leaves it off, so a missing include still fails there)" OFF)
option(RIDGELINE_TSAN_SUITE "Tests: the tsan preset's set (parallel_runner_tests and tests/sanitizers) in place of campaigns_tests and world_tests" OFF)
if(RIDGELINE_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "RIDGELINE_BUILD_FUZZERS needs clang (libFuzzer); use the asan preset")
endif()

# Modules, lowest layer first; each may include only the modules below it
# (docs/architecture.md): core (errors, random streams, limits) <- world <-
# vehicle <- gnc; core <- results; gnc + results <- sim (one flight) <-
# campaigns (specs, the campaign engine) <- cli (the ridgeline program).
# test_support (world, vehicle) serves only the tests and the benchmarks.
add_subdirectory(core)
add_subdirectory(world)
add_subdirectory(vehicle)
add_subdirectory(gnc)
add_subdirectory(results)
add_subdirectory(sim)
add_subdirectory(campaigns)
add_subdirectory(cli)
if(RIDGELINE_PRECOMPILE_HEADERS)
  foreach(target ridgeline_core ridgeline_world ridgeline_vehicle ridgeline_gnc ridgeline_results ridgeline_sim
                 ridgeline_campaigns ridgeline)
    target_precompile_headers(${target} PRIVATE "${PROJECT_SOURCE_DIR}/cmake/precompiled_library_headers.h")
  endforeach()
endif()
if(RIDGELINE_BUILD_TESTS OR RIDGELINE_BUILD_BENCHMARKS)
  add_subdirectory(test_support)
endif()

if(RIDGELINE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(RIDGELINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The fuzz harnesses: libFuzzer programs (RIDGELINE_BUILD_FUZZERS), else corpus
# replays registered with the tests (tests/fuzz/CMakeLists.txt).
if(RIDGELINE_BUILD_FUZZERS OR (RIDGELINE_BUILD_TESTS AND NOT RIDGELINE_TSAN_SUITE))
  add_subdirectory(tests/fuzz)
endif()
