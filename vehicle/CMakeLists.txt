add_library(ridgeline_vehicle
  barometer.cc
  gnss.cc
  magnetometer.cc
  imu.cc
  quadrotor_dynamics.cc
  rangefinder.cc
  sensor_fault.cc
  surface_return.cc
  vehicle_model.cc
  vehicle_state.cc
  wind_model.cc)
add_library(Ridgeline::vehicle ALIAS ridgeline_vehicle)
ridgeline_configure_target(ridgeline_vehicle)
target_link_libraries(ridgeline_vehicle PUBLIC Ridgeline::world Eigen3::Eigen)
