find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module, mirrored after the module folders.
function(ridgeline_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  ridgeline_configure_target(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RIDGELINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RIDGELINE_BINARY="$<TARGET_FILE:ridgeline>")
  # A test body does little work of its own: -O1 compiles it in about 0.8 of
  # -O3's time, and the libraries it tests keep the build's optimisation.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  if(RIDGELINE_PRECOMPILE_HEADERS)
    target_precompile_headers(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/precompiled_test_headers.h")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB core_tests CONFIGURE_DEPENDS core/*_test.cc)
file(GLOB world_tests CONFIGURE_DEPENDS world/*_test.cc)
file(GLOB vehicle_tests CONFIGURE_DEPENDS vehicle/*_test.cc)
file(GLOB gnc_tests CONFIGURE_DEPENDS gnc/*_test.cc)
file(GLOB results_tests CONFIGURE_DEPENDS results/*_test.cc)
list(FILTER results_tests EXCLUDE REGEX "/openturns_reference_test\\.cc$")
file(GLOB sim_tests CONFIGURE_DEPENDS sim/*_test.cc)
file(GLOB campaigns_tests CONFIGURE_DEPENDS campaigns/*_test.cc)
file(GLOB cli_tests CONFIGURE_DEPENDS cli/*_test.cc)

ridgeline_add_test_suite(core_tests SOURCES ${core_tests} LIBRARIES Ridgeline::core)
ridgeline_add_test_suite(vehicle_tests SOURCES ${vehicle_tests} LIBRARIES Ridgeline::vehicle Ridgeline::test_support)
ridgeline_add_test_suite(gnc_tests SOURCES ${gnc_tests} LIBRARIES Ridgeline::gnc)
ridgeline_add_test_suite(results_tests SOURCES ${results_tests} LIBRARIES Ridgeline::results)
add_dependencies(results_tests ridgeline)
# OpenTURNS 1.20 (Debian libopenturns-dev), the independent reference
# implementation of the rare-event estimators' tests; linked into this test
# executable only, its headers -isystem (an imported target's).
find_package(OpenTURNS 1.20 CONFIG QUIET)
if(NOT OpenTURNS_FOUND OR NOT TARGET OT)
  message(FATAL_ERROR "OpenTURNS 1.20 (Debian package libopenturns-dev) not found; the tests "
                      "(RIDGELINE_BUILD_TESTS) need it: run scripts/setup.sh")
endif()
ridgeline_add_test_suite(openturns_reference_tests SOURCES results/openturns_reference_test.cc
  LIBRARIES Ridgeline::results OT)
if(RIDGELINE_TSAN_SUITE)
  # tsan preset (docs/reliability.md): of the campaigns and world suites, only
  # the files whose tests run threads (the campaign runner, the determinism
  # suite, the world hash per thread), so the TSan build stays short; same
  # test names as in campaigns_tests and world_tests. And TSan's own check.
  ridgeline_add_test_suite(parallel_runner_tests
    SOURCES campaigns/campaign_engine_test.cc cli/ridgeline_cli_test.cc campaigns/determinism_test.cc
            sim/divergence_monitor_test.cc world/world_geometry_test.cc
    LIBRARIES Ridgeline::campaigns Ridgeline::world Ridgeline::test_support Ridgeline::Bullet Ridgeline::OctoMap)
  add_dependencies(parallel_runner_tests ridgeline)
  add_subdirectory(sanitizers)
else()
  ridgeline_add_test_suite(world_tests SOURCES ${world_tests}
    LIBRARIES Ridgeline::world Ridgeline::test_support Ridgeline::Bullet Ridgeline::OctoMap GDAL::GDAL TBB::tbb)
  ridgeline_add_test_suite(sim_tests SOURCES ${sim_tests} LIBRARIES Ridgeline::campaigns Ridgeline::test_support)
  ridgeline_add_test_suite(campaigns_tests SOURCES ${campaigns_tests} LIBRARIES Ridgeline::campaigns)
  ridgeline_add_test_suite(cli_tests SOURCES ${cli_tests} LIBRARIES Ridgeline::campaigns)
  add_dependencies(sim_tests ridgeline)
  add_dependencies(campaigns_tests ridgeline)
  add_dependencies(cli_tests ridgeline)
endif()

# The report in headless Chromium (Debian chromium + playwright-core from
# results/report/node_modules, both installed by scripts/setup.sh); the
# screenshot stays in report_browser_test/report_screenshot.png.
find_program(RIDGELINE_NODE node)
add_test(NAME results.report_browser
  COMMAND ${RIDGELINE_NODE} ${PROJECT_SOURCE_DIR}/tests/results/report_browser_test.mjs
          $<TARGET_FILE:ridgeline> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_browser_test)
set_tests_properties(results.report_browser PROPERTIES TIMEOUT 180)

# The module graph of docs/architecture.md on the sources' includes.
add_test(NAME architecture.layering COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check-layering.py ${PROJECT_SOURCE_DIR})

# The Kubernetes manifests of deploy/kubernetes against the Kubernetes API
# schema (kubernetes-models, pinned; installed by scripts/setup.sh).
add_test(NAME deploy.kubernetes_manifests
  COMMAND ${RIDGELINE_NODE} ${PROJECT_SOURCE_DIR}/deploy/kubernetes/validate.mjs)

# Reliability (docs/reliability.md): SIGKILL at 20 seeded moments + --resume,
# and disk full / read-only output during a run. The first is also part of the
# determinism suite (its resumed run equals an uninterrupted one byte for byte).
add_test(NAME campaigns.kill_resume
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/campaigns/kill_resume_test.py
          $<TARGET_FILE:ridgeline> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/kill_resume_test)
add_test(NAME campaigns.disk_full_and_permissions
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/campaigns/disk_full_test.sh
          $<TARGET_FILE:ridgeline> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/disk_full_test)
set_tests_properties(campaigns.kill_resume PROPERTIES TIMEOUT 120 LABELS "determinism;faults")
set_tests_properties(campaigns.disk_full_and_permissions PROPERTIES TIMEOUT 120 LABELS faults)
# The determinism label of the discovered GoogleTest tests (after their include files).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${PROJECT_SOURCE_DIR}/tests/campaigns/determinism_labels.cmake)
# Smoke pass of the benchmarks (docs/performance.md): every benchmark binary
# once with a tiny minimum time, and `ridgeline bench --smoke`. They check
# that the programs run and agree with themselves (bench exits 70 when the 1-
# and 2-thread campaign records differ); no timing is asserted.
if(RIDGELINE_BUILD_BENCHMARKS)
  foreach(benchmark_program world_benchmark flight_benchmark navigation_ekf_benchmark)
    add_test(NAME benchmarks.smoke.${benchmark_program}
      COMMAND $<TARGET_FILE:${benchmark_program}> --benchmark_min_time=0.000001)
    set_tests_properties(benchmarks.smoke.${benchmark_program} PROPERTIES TIMEOUT 300 LABELS benchmarks)
  endforeach()
  add_test(NAME benchmarks.smoke.ridgeline_bench COMMAND $<TARGET_FILE:ridgeline> bench --smoke --json)
  set_tests_properties(benchmarks.smoke.ridgeline_bench PROPERTIES TIMEOUT 300 LABELS benchmarks)
endif()
