# Code used only by the tests and the benchmarks, not by the shipped libraries:
# reference computations (Allan deviation, rotor-footprint terrain queries, ray
# sweeps) and the tests' helpers for running the ridgeline binary.
add_library(ridgeline_test_support
  allan_deviation.cc
  ray_sweep.cc
  rotor_terrain.cc)
add_library(Ridgeline::test_support ALIAS ridgeline_test_support)
ridgeline_configure_target(ridgeline_test_support)
target_link_libraries(ridgeline_test_support PUBLIC Ridgeline::vehicle Ridgeline::world Eigen3::Eigen)
