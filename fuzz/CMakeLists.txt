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
# (dwell_scenario) and the CLI's budget file (dwell_cli). The layers below them
# share one precompiled header (dwell_pch), which the flag would have to change
# for every layer; they stay uninstrumented (the sanitizers still check them).
# (dwell_scenario's own precompiled header is compiled with its flags.)
foreach(target dwell_scenario dwell_cli)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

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

dwell_add_fuzz_target(scenario DEPENDS dwell::scenario)
dwell_add_fuzz_target(overrides DEPENDS dwell::scenario)
dwell_add_fuzz_target(budget DEPENDS dwell_cli)
