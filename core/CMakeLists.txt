add_library(ridgeline_core
  content_hash.cc
  field_error.cc
  heap_reuse.cc
  huge_pages.cc
  random_stream.cc)
add_library(Ridgeline::core ALIAS ridgeline_core)
ridgeline_configure_target(ridgeline_core)
target_include_directories(ridgeline_core PUBLIC "${PROJECT_SOURCE_DIR}")
