add_library(ridgeline_results
  flight_metrics.cc
  flight_trace.cc)
add_library(Ridgeline::results ALIAS ridgeline_results)
ridgeline_configure_target(ridgeline_results)
target_link_libraries(ridgeline_results PUBLIC Ridgeline::world)
