# Tests mirror the source tree: tests/<layer>/<concept>_test.cpp.
find_package(GTest REQUIRED)
find_package(rapidcheck CONFIG QUIET)
include(GoogleTest)

# The tests' own code at -O1 in release (a third less compile time than -O3),
# and at -O0 without debug information under the sanitizers (the asan preset),
# where instrumenting optimised code costs most: what a test checks runs in the
# libraries, built with the preset's flags. Measured on a fresh clone: -O0 -g0
# took the asan build from 543 s to 385 s (with the unity builds of the scenario
# layer and the CLI); in release, -O0 cost more test time and more compile time
# (with the precompiled header) than it saved. An ASan report in test code still
# names the function; in the libraries it has file and line. Under the
# sanitizers the test code is instrumented by AddressSanitizer only
# (DWELL_ADDRESS_SANITIZER_ONLY, cmake/DwellOptions.cmake): UBSan checks the
# libraries and the CLI, the code under test.
set(DWELL_TEST_OPT $<$<CONFIG:Release>:-O1> $<$<CONFIG:Debug>:-O0 -g0>)

# The precompiled header every test reuses (support/precompiled.hpp). REUSE_FROM
# needs the same flags: the tests' (DWELL_TEST_OPT, dwell_options, GoogleTest's
# and dwell::math's definitions), which dwell_add_test gives each test too.
add_library(dwell_test_pch OBJECT support/precompiled.cpp)
target_link_libraries(dwell_test_pch PRIVATE GTest::gtest dwell::math dwell_options)
target_compile_options(dwell_test_pch PRIVATE ${DWELL_TEST_OPT})
set_target_properties(dwell_test_pch PROPERTIES DWELL_ADDRESS_SANITIZER_ONLY ON)
target_precompile_headers(dwell_test_pch PRIVATE support/precompiled.hpp)

# dwell_add_test(<name> [OPTIMIZED] [COST s] SOURCES ... DEPENDS ...): a GoogleTest
# executable whose cases are registered with CTest one by one (the whole
# executable as one test under the sanitizers). OPTIMIZED: under the sanitizers
# the test's own code at -O1, without the precompiled header (built at -O0,
# which GCC then refuses): for a test that integrates or samples in its own
# code, where -O0 costs more test time than it saves compile time
# (control_unicycle_stiffness_test 13 s at -O1, 70 s at -O0; region_laws_test
# over 5 minutes at -O0). COST <seconds>: under the sanitizers, the executable's
# time measured on a fresh clone (2026-12-18), so that the longest start first
# and none is left running alone at the end (golden_test, the last one added,
# was a 17 s tail).
function(dwell_add_test name)
  cmake_parse_arguments(ARG "OPTIMIZED" "COST" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main dwell_options)
  # The test's own code at DWELL_TEST_OPT. Without -ffast-math and with
  # -ffp-contract=off the optimisation level does not change a floating-point
  # result, so an inline library function compiled here computes the same bits
  # as in the libraries (golden_test holds it).
  set_target_properties(${name} PROPERTIES DWELL_ADDRESS_SANITIZER_ONLY ON)
  if(ARG_OPTIMIZED AND CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_options(${name} PRIVATE -O1 -g0)
  else()
    target_compile_options(${name} PRIVATE ${DWELL_TEST_OPT} -Winvalid-pch)
    target_link_libraries(${name} PRIVATE dwell::math)  # the definitions the precompiled header was built with
    target_precompile_headers(${name} REUSE_FROM dwell_test_pch)
  endif()
  # Under the sanitizers each executable is one CTest test, its cases in one
  # process: a process of an instrumented binary takes about 0.1 s to start and
  # end, which made 960 of the 1 165 cases (108 s of the asan preset's test time).
  # The release preset registers each case, so a failure there is named by CTest.
  if(DWELL_SANITIZE)
    add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
    set_tests_properties(${name} PROPERTIES TIMEOUT 900)
    if(ARG_COST)
      set_tests_properties(${name} PROPERTIES COST ${ARG_COST})
    endif()
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)
  endif()
endfunction()

add_subdirectory(math)
add_subdirectory(theory)
add_subdirectory(models)
add_subdirectory(regions)
add_subdirectory(learning)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(planning)
add_subdirectory(supervisor)
add_subdirectory(supervisor/designs)  # the chapter 5 explorer design
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(apps)
add_subdirectory(golden)
if(NOT DWELL_SANITIZE)  # the installed archives would need the sanitizer runtime
  add_subdirectory(install)
endif()
