# Tests mirror the source tree: tests/<layer>/<concept>_test.cpp.
find_package(GTest REQUIRED)
find_package(rapidcheck CONFIG QUIET)
include(GoogleTest)

# The tests' own code at -O0 in every preset, without debug information under
# the sanitizers (the asan preset): what a test checks runs in the libraries,
# built with the preset's flags, and the optimiser's time on the test code is
# most of a test file's compile time (tests/scenario/sweep_test.cpp without its
# precompiled header: 19.9 s at -O1 against 13.2 s at -O0 in release; 29.5 s at
# -O1 -g1 against 14.7 s at -O0 -g0 with AddressSanitizer). An ASan report in
# test code still names the function; in the libraries it has file and line.
# Under the sanitizers the test code is instrumented by AddressSanitizer only
# (DWELL_ADDRESS_SANITIZER_ONLY, cmake/DwellOptions.cmake): UBSan checks the
# libraries and the CLI, the code under test.
set(DWELL_TEST_OPT -O0 $<$<CONFIG:Debug>:-g0>)

# The precompiled header every test reuses (support/precompiled.hpp). REUSE_FROM
# needs the same flags: the tests' (DWELL_TEST_OPT, dwell_options, GoogleTest's
# and dwell::math's definitions), which dwell_add_test gives each test too.
add_library(dwell_test_pch OBJECT support/precompiled.cpp)
target_link_libraries(dwell_test_pch PRIVATE GTest::gtest dwell::math dwell_options)
target_compile_options(dwell_test_pch PRIVATE ${DWELL_TEST_OPT})
set_target_properties(dwell_test_pch PROPERTIES DWELL_ADDRESS_SANITIZER_ONLY ON)
target_precompile_headers(dwell_test_pch PRIVATE support/precompiled.hpp)

# dwell_add_test(<name> SOURCES ... DEPENDS ...): a GoogleTest executable whose
# cases are registered with CTest one by one (the whole executable as one test
# under the sanitizers).
function(dwell_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main dwell_options)
  # The test's own code at DWELL_TEST_OPT. Without -ffast-math and with
  # -ffp-contract=off the optimisation level does not change a floating-point
  # result, so an inline library function compiled here computes the same bits
  # as in the libraries (golden_test holds it).
  target_compile_options(${name} PRIVATE ${DWELL_TEST_OPT} -Winvalid-pch)
  set_target_properties(${name} PROPERTIES DWELL_ADDRESS_SANITIZER_ONLY ON)
  target_link_libraries(${name} PRIVATE dwell::math)  # the definitions the precompiled header was built with
  target_precompile_headers(${name} REUSE_FROM dwell_test_pch)
  # Under the sanitizers each executable is one CTest test, its cases in one
  # process: a process of an instrumented binary takes about 0.1 s to start and
  # end, which made 960 of the 1 165 cases (108 s of the asan preset's test time).
  # The release preset registers each case, so a failure there is named by CTest.
  if(DWELL_SANITIZE)
    add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
    set_tests_properties(${name} PROPERTIES TIMEOUT 900)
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
