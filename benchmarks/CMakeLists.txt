find_package(benchmark REQUIRED)

add_executable(world_benchmark world_benchmark.cc)
ridgeline_configure_target(world_benchmark)
target_link_libraries(world_benchmark PRIVATE Ridgeline::world Ridgeline::test_support benchmark::benchmark)

add_executable(navigation_ekf_benchmark navigation_ekf_benchmark.cc)
ridgeline_configure_target(navigation_ekf_benchmark)
target_link_libraries(navigation_ekf_benchmark PRIVATE Ridgeline::gnc benchmark::benchmark)
add_executable(flight_benchmark flight_benchmark.cc)
ridgeline_configure_target(flight_benchmark)
target_link_libraries(flight_benchmark PRIVATE Ridgeline::campaigns TBB::tbb benchmark::benchmark)
target_compile_definitions(flight_benchmark PRIVATE RIDGELINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
