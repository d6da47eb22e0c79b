find_package(benchmark REQUIRED)

add_executable(world_benchmark world_benchmark.cc)
ridgeline_configure_target(world_benchmark)
target_link_libraries(world_benchmark PRIVATE Ridgeline::world benchmark::benchmark)
