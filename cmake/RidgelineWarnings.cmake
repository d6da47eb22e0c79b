# Project-wide warning policy, applied per target (never through global flags).
add_library(ridgeline_warnings INTERFACE)
add_library(Ridgeline::warnings ALIAS ridgeline_warnings)
target_compile_options(ridgeline_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  # GCC 12 reports false -Wrestrict positives on std::string concatenation at -O3 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${RIDGELINE_WERROR}>:-Werror>)
option(RIDGELINE_WERROR "Treat warnings in project code as errors" ON)

# Every project target: C++20, warnings, the shared include root.
function(ridgeline_configure_target target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_link_libraries(${target} PRIVATE Ridgeline::warnings)
endfunction()
