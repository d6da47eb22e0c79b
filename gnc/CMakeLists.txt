add_library(ridgeline_gnc
  attitude_controller.cc
  autopilot_height_controller.cc
  barometer_aid_source.cc
  cascade_height_controller.cc
  control_allocator.cc
  gnc_config.cc
  gnss_aid_source.cc
  height_loop_analysis.cc
  height_setpoint_generator.cc
  hover_thrust_estimator.cc
  magnetometer_aid_source.cc
  navigation_ekf.cc
  navigation_filter_core.cc
  paper_vertical_velocity_ekf.cc
  pid_controller.cc
  range_aid_source.cc
  raw_range_estimator.cc
  single_loop_height_controller.cc
  track_controller.cc
  transfer_function.cc)
add_library(Ridgeline::gnc ALIAS ridgeline_gnc)
ridgeline_configure_target(ridgeline_gnc)
target_link_libraries(ridgeline_gnc PUBLIC Ridgeline::vehicle)
