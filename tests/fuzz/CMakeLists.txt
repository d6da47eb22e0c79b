# libFuzzer harnesses, one per input reader (docs/reliability.md, "Fuzzing").
# With RIDGELINE_BUILD_FUZZERS (asan preset, clang) the libraries are built
# with -fsanitize=fuzzer-no-link,address,undefined and the harnesses add
# -fsanitize=fuzzer (libFuzzer's main). Otherwise (any compiler, e.g. the gcc
# release build) each harness links fuzz_replay_main.cc and replays its seed
# corpus corpus/<reader>/ as the ctest test fuzz.replay.<harness>.
add_custom_target(ridgeline_fuzzers)

function(ridgeline_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  if(RIDGELINE_BUILD_FUZZERS)
    add_executable(${name} ${name}.cc)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${name}.cc fuzz_replay_main.cc)
    string(REPLACE "_fuzzer" "" corpus ${name})
    add_test(NAME fuzz.replay.${name} COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
    set_tests_properties(fuzz.replay.${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
  ridgeline_configure_target(${name})
  target_compile_definitions(${name} PRIVATE RIDGELINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
  add_dependencies(ridgeline_fuzzers ${name})
endfunction()

ridgeline_add_fuzzer(spec_fuzzer LIBRARIES Ridgeline::campaigns)
ridgeline_add_fuzzer(dem_fuzzer LIBRARIES Ridgeline::world GDAL::GDAL)
ridgeline_add_fuzzer(heightmap_fuzzer LIBRARIES Ridgeline::world GDAL::GDAL)
ridgeline_add_fuzzer(octomap_fuzzer LIBRARIES Ridgeline::world)
ridgeline_add_fuzzer(record_fuzzer LIBRARIES Ridgeline::campaigns)
ridgeline_add_fuzzer(manifest_fuzzer LIBRARIES Ridgeline::results Ridgeline::campaigns)
