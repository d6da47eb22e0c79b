configure_file(version.h.in "${PROJECT_BINARY_DIR}/generated/campaigns/version.h" @ONLY)

add_library(ridgeline_campaigns
  atomic_file.cc
  campaign_runner.cc
  campaign_spec.cc
  directory_lock.cc
  dispersion.cc
  divergence_monitor.cc
  flight_deadline.cc
  progress_reporter.cc
  record_store.cc
  shard_selection.cc
  campaign_merge.cc
  nonlinear_loop_tuning.cc
  flight_replay.cc
  flight_simulation.cc
  flight_truth.cc
  input_files.cc
  scenario_spec.cc
  spec_json.cc
  world_extent.cc)
add_library(Ridgeline::campaigns ALIAS ridgeline_campaigns)
ridgeline_configure_target(ridgeline_campaigns)
target_include_directories(ridgeline_campaigns PUBLIC "${PROJECT_BINARY_DIR}/generated")
target_link_libraries(ridgeline_campaigns
  PUBLIC Ridgeline::gnc Ridgeline::results Ridgeline::world nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb)

add_executable(ridgeline
  cli/bench_command.cc
  cli/command_line.cc
  cli/compare_command.cc
  cli/fly_command.cc
  cli/gate_command.cc
  cli/merge_command.cc
  cli/output_guard.cc
  cli/paper_command.cc
  cli/replay_command.cc
  cli/report_command.cc
  cli/ridgeline_main.cc
  cli/run_command.cc
  cli/tune_command.cc
  cli/validate_command.cc
  cli/world_command.cc)
ridgeline_configure_target(ridgeline)
target_link_libraries(ridgeline PRIVATE Ridgeline::campaigns)
target_compile_definitions(ridgeline PRIVATE RIDGELINE_REPORT_ASSETS_DIR="${PROJECT_SOURCE_DIR}/results/report/node_modules"
  RIDGELINE_BENCH_SPEC="${PROJECT_SOURCE_DIR}/benchmarks/specs/bench_corridor.json")
set_target_properties(ridgeline PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
