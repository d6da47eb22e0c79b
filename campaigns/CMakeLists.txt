configure_file(version.h.in "${PROJECT_BINARY_DIR}/generated/campaigns/version.h" @ONLY)

add_library(ridgeline_campaigns
  atomic_file.cc
  campaign_merge.cc
  campaign_runner.cc
  campaign_spec.cc
  directory_lock.cc
  dispersion.cc
  flight_replay.cc
  input_files.cc
  progress_reporter.cc
  rare_event_run.cc
  record_store.cc
  sampling_design.cc
  sensitivity_analysis.cc
  shard_selection.cc
  spec_json.cc
  until_decided.cc)
add_library(Ridgeline::campaigns ALIAS ridgeline_campaigns)
ridgeline_configure_target(ridgeline_campaigns)
target_include_directories(ridgeline_campaigns PUBLIC "${PROJECT_BINARY_DIR}/generated")
target_link_libraries(ridgeline_campaigns
  PUBLIC Ridgeline::sim nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb)
