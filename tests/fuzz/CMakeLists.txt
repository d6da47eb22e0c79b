# libFuzzer harnesses, one per input reader (docs/reliability.md, "Fuzzing").
# The libraries are built with -fsanitize=fuzzer-no-link,address,undefined by
# the asan preset; the harnesses add -fsanitize=fuzzer (libFuzzer's main).
add_custom_target(ridgeline_fuzzers)

function(ridgeline_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBRARIES" ${ARGN})
  add_executable(${name} ${name}.cc)
  ridgeline_configure_target(${name})
  target_compile_definitions(${name} PRIVATE RIDGELINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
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
