add_library(ridgeline_sim
  divergence_monitor.cc
  flight.cc
  flight_deadline.cc
  flight_simulation.cc
  flight_step_sink.cc
  flight_ulog.cc
  flight_summary.cc
  flight_truth.cc
  flight_world.cc
  nonlinear_loop_tuning.cc
  platform_step.cc
  scenario_spec.cc
  world_extent.cc)
add_library(Ridgeline::sim ALIAS ridgeline_sim)
ridgeline_configure_target(ridgeline_sim)
target_link_libraries(ridgeline_sim
  PUBLIC Ridgeline::gnc Ridgeline::results Ridgeline::world nlohmann_json::nlohmann_json)
