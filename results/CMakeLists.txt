find_package(Boost 1.74 REQUIRED)

add_library(ridgeline_results
  campaign_statistics.cc
  flight_metrics.cc
  flight_outcome.cc
  flight_record.cc
  flight_table.cc
  flight_table_loader.cc
  flight_trace.cc
  gates.cc
  number_format.cc
  json_input.cc
  paired_comparison.cc
  record_checksum.cc
  safe_name.cc
  report_html.cc
  statistics.cc)
add_library(Ridgeline::results ALIAS ridgeline_results)
ridgeline_configure_target(ridgeline_results)
target_link_libraries(ridgeline_results PUBLIC Ridgeline::core nlohmann_json::nlohmann_json PRIVATE Boost::headers)
