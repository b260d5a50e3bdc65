# -DTCLVM_COVERAGE=ON: gcov instrumentation of lib/ for the line coverage report of
# scripts/coverage.sh. Only lib/'s targets are instrumented (the report covers lib/), so the
# tests, tools and experiments compile exactly as in the Release build and come from
# ccache. -O1 rather than -O3: line counts then map to source lines (inlining at -O3 folds
# lines away) while the suite stays within a few times its Release run time (an -O0
# build of Eigen code is 10-50x slower).
option(TCLVM_COVERAGE "Instrument lib/ for gcov line coverage (scripts/coverage.sh)" OFF)
if(TCLVM_COVERAGE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "TCLVM_COVERAGE needs GCC (gcov); the compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Every executable links the gcov runtime that the instrumented libraries call.
  add_link_options(--coverage)
endif()

# Called after add_subdirectory(lib): instruments the static libraries defined there.
function(tclvm_instrument_for_coverage dir)
  if(NOT TCLVM_COVERAGE)
    return()
  endif()
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "STATIC_LIBRARY")
      # After the Release flags on the command line, so this -O1 wins over their -O3.
      target_compile_options(${t} PRIVATE --coverage -O1 -g -fprofile-update=atomic)
      # Code that ends its process without exit handlers (MPI_Abort) writes the counters first.
      target_compile_definitions(${t} PRIVATE TCLVM_COVERAGE_BUILD=1)
    endif()
  endforeach()
endfunction()
