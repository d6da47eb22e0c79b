find_package(Boost 1.74 REQUIRED)

# The report's script is an asset file, compiled in as a string; editing it
# re-runs this step.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS report/report.js)
file(READ report/report.js RIDGELINE_REPORT_SCRIPT)
string(FIND "${RIDGELINE_REPORT_SCRIPT}" ")RIDGELINE_JS\"" report_script_delimiter)
if(NOT report_script_delimiter EQUAL -1)
  message(FATAL_ERROR "results/report/report.js contains the string delimiter )RIDGELINE_JS\"")
endif()
configure_file(report/report_script.h.in "${PROJECT_BINARY_DIR}/generated/results/report_script.h" @ONLY)

add_library(ridgeline_results
  campaign_statistics.cc
  cma_es_search.cc
  flight_margins.cc
  flight_metrics.cc
  flight_outcome.cc
  flight_record.cc
  flight_table.cc
  flight_table_loader.cc
  flight_trace.cc
  gates.cc
  importance_sampling.cc
  number_format.cc
  json_input.cc
  paired_comparison.cc
  rare_event_estimate.cc
  rare_event_gate.cc
  record_checksum.cc
  safe_name.cc
  sensitivity_indices.cc
  sequential_gates.cc
  sequential_operating.cc
  report_html.cc
  statistics.cc
  subset_simulation.cc
  ulog_writer.cc)
add_library(Ridgeline::results ALIAS ridgeline_results)
ridgeline_configure_target(ridgeline_results)
target_include_directories(ridgeline_results PRIVATE "${PROJECT_BINARY_DIR}/generated")
target_link_libraries(ridgeline_results PUBLIC Ridgeline::core nlohmann_json::nlohmann_json Eigen3::Eigen PRIVATE Boost::headers)
