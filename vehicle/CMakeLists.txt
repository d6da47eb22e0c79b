add_library(ridgeline_vehicle
  barometer.cc
  imu.cc
  quadrotor_dynamics.cc
  rangefinder.cc
  vehicle_model.cc
  vehicle_state.cc)
add_library(Ridgeline::vehicle ALIAS ridgeline_vehicle)
ridgeline_configure_target(ridgeline_vehicle)
target_link_libraries(ridgeline_vehicle PUBLIC Ridgeline::world Eigen3::Eigen)
