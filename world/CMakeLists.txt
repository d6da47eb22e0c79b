add_library(ridgeline_world
  collision_world.cc
  dem_raster.cc
  gdal_error_capture.cc
  occupancy_map.cc
  octomap_binary_file.cc
  octomap_terrain.cc
  surface_region.cc
  voxel_brick_map.cc
  world_export.cc
  world_geometry.cc
  world_spec.cc)
add_library(Ridgeline::world ALIAS ridgeline_world)
ridgeline_configure_target(ridgeline_world)
target_link_libraries(ridgeline_world
  PUBLIC Ridgeline::core Eigen3::Eigen
  PRIVATE Ridgeline::Bullet Ridgeline::OctoMap GDAL::GDAL PNG::PNG TBB::tbb)
