# Git revision baked into the binary for manifests ("unknown" outside a checkout).
execute_process(COMMAND git -C "${CMAKE_CURRENT_SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE RIDGELINE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE _git_result)
if(NOT _git_result EQUAL 0 OR RIDGELINE_GIT_REVISION STREQUAL "")
  set(RIDGELINE_GIT_REVISION "unknown")
endif()
