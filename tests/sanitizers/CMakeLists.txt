# ThreadSanitizer's own check for the tsan preset (docs/reliability.md): a race
# in a tbb::parallel_for body must be reported, and the runner's pattern (own
# slots, read after parallel_for returns) must not be. Built with
# RIDGELINE_TSAN_SUITE (tsan preset only: it needs -fsanitize=thread).
add_executable(tbb_race_canary tbb_race_canary.cc)
ridgeline_configure_target(tbb_race_canary)
target_link_libraries(tbb_race_canary PRIVATE TBB::tbb)
add_test(NAME sanitizers.tsan_reports_a_race_in_a_parallel_for_body COMMAND tbb_race_canary race)
set_tests_properties(sanitizers.tsan_reports_a_race_in_a_parallel_for_body PROPERTIES
  PASS_REGULAR_EXPRESSION "SUMMARY: ThreadSanitizer: data race [^\n]*tbb_race_canary\\.cc")
add_test(NAME sanitizers.tsan_silent_on_slots_read_after_parallel_for COMMAND tbb_race_canary clean)
set_tests_properties(sanitizers.tsan_silent_on_slots_read_after_parallel_for PROPERTIES
  FAIL_REGULAR_EXPRESSION "ThreadSanitizer")
