# libFuzzer targets for what reads a user's text (fuzz/README.md): the scenario
# loader, `--set` overrides and the budget file. Built with DWELL_FUZZ=ON, which
# needs clang (the fuzz preset); with BUILD_TESTING each target also runs for
# DWELL_FUZZ_SECONDS from its committed corpus as a test (label fuzz).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DWELL_FUZZ = ON needs clang for libFuzzer (Debian's clang-14 and libclang-rt-14-dev, "
                      "scripts/install-deps.sh); the C++ compiler is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}")
endif()
set(DWELL_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs as a test")

# Coverage feedback for the libraries that take the input apart: the loaders
# (dwell_scenario) and the CLI's budget file (dwell_cli), compiled a second time
# for the fuzz targets only, with libFuzzer's instrumentation
# (-fsanitize=fuzzer-no-link). The tests keep the uninstrumented libraries:
# linked into them, the instrumented copies' inline 8-bit counters (one byte per
# edge, also in every Eigen accessor they instantiate) are shared by a sweep's
# threads, and the cache line each sits in goes back and forth between the cores
# (SweepHypothesis, two threads, 17 times slower). The layers below them stay
# uninstrumented (the sanitizers still check them).
function(dwell_fuzz_instrumented_copy lib)
  cmake_parse_arguments(ARG "" "" "REPLACE" ${ARGN})  # REPLACE <old> <new>: link <new> where `lib` links <old>
  get_target_property(sources ${lib} SOURCES)
  get_target_property(dir ${lib} SOURCE_DIR)
  list(TRANSFORM sources PREPEND "${dir}/" REGEX "^[^/]")
  add_library(${lib}_fuzz STATIC ${sources})
  # What the library's own files are compiled with, and what it hands on.
  foreach(property COMPILE_DEFINITIONS COMPILE_OPTIONS INCLUDE_DIRECTORIES LINK_LIBRARIES
                   INTERFACE_INCLUDE_DIRECTORIES INTERFACE_LINK_LIBRARIES)
    get_target_property(value ${lib} ${property})
    if(value)
      if(ARG_REPLACE)
        list(GET ARG_REPLACE 0 from)
        list(GET ARG_REPLACE 1 to)
        list(TRANSFORM value REPLACE "^${from}$" "${to}")
      endif()
      set_property(TARGET ${lib}_fuzz PROPERTY ${property} "${value}")
    endif()
  endforeach()
  # In a Debug tree -O0, a third less compile time: only the fuzz targets link these copies, and
  # they parse (the fuzz preset builds them at its -O2).
  target_compile_options(${lib}_fuzz PRIVATE -fsanitize=fuzzer-no-link $<$<CONFIG:Debug>:-O0>)
  # Generated sources (the embedded scenarios and examples) come from the original's directory.
  add_dependencies(${lib}_fuzz ${lib})
endfunction()
dwell_fuzz_instrumented_copy(dwell_scenario)
dwell_fuzz_instrumented_copy(dwell_cli REPLACE dwell::scenario dwell_scenario_fuzz)

function(dwell_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE dwell_options ${ARG_DEPENDS})
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  if(BUILD_TESTING)
    # New inputs go to the build tree's corpus (first directory), the committed
    # one (second) is only read; a finding is saved under artifacts/.
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${scratch} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
    add_test(NAME fuzz_${name}
             COMMAND ${name}_fuzz -max_total_time=${DWELL_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                     -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}-
                     ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    # Started first (a high COST), so that its fixed seconds overlap the many short tests instead of
    # ending the run with two of them side by side.
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300 COST 10000)
  endif()
endfunction()

dwell_add_fuzz_target(scenario DEPENDS dwell_scenario_fuzz)
dwell_add_fuzz_target(overrides DEPENDS dwell_scenario_fuzz)
dwell_add_fuzz_target(budget DEPENDS dwell_cli_fuzz)
