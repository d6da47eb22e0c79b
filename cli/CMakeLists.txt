add_executable(ridgeline
  bench_command.cc
  campaign_gates.cc
  command_line.cc
  compare_command.cc
  estimate_command.cc
  flight_outputs.cc
  fly_command.cc
  gate_command.cc
  merge_command.cc
  output_guard.cc
  paper_command.cc
  rare_event_cli.cc
  replay_command.cc
  report_command.cc
  ridgeline_main.cc
  run_command.cc
  search_command.cc
  stop_request.cc
  sensitivity_command.cc
  tune_command.cc
  tuning_json.cc
  validate_command.cc
  world_command.cc)
ridgeline_configure_target(ridgeline)
target_link_libraries(ridgeline PRIVATE Ridgeline::campaigns)
target_compile_definitions(ridgeline PRIVATE RIDGELINE_REPORT_ASSETS_DIR="${PROJECT_SOURCE_DIR}/results/report/node_modules"
  RIDGELINE_BENCH_SPEC="${PROJECT_SOURCE_DIR}/benchmarks/specs/bench_corridor.json"
  RIDGELINE_BENCH_SCAN="${PROJECT_SOURCE_DIR}/campaigns/specs/data/yard_scan.bt")
set_target_properties(ridgeline PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
