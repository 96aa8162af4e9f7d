dwell_add_test(scenario_test SOURCES scenario_test.cpp yaml_reader_test.cpp DEPENDS dwell::scenario)
dwell_add_test(sweep_test COST 25 SOURCES sweep_test.cpp DEPENDS dwell::scenario dwell_cli)
target_compile_definitions(scenario_test PRIVATE DWELL_SCENARIOS_DOC="${PROJECT_SOURCE_DIR}/docs/SCENARIOS.md")
dwell_add_test(scenario_chapter2_test COST 11 SOURCES chapter2_scenario_test.cpp DEPENDS dwell::scenario)
# chapter 5's relay scenarios (the §5.5 test setup compiled with it, to check the built-ins keep it)
dwell_add_test(scenario_chapter5_test COST 11 SOURCES chapter5_scenario_test.cpp ../support/relay_setup.cpp
  DEPENDS dwell::scenario dwell::learning)
# Theorem 5.1's Monte-Carlo over 1000 seeds of each variant (16 in the case itself): label long,
# which the release test preset leaves out (CI time: 31-42 s measured); `ctest --preset long` runs it.
if(NOT DWELL_SANITIZE)
  add_test(NAME chapter5_relay_1000_seeds COMMAND scenario_chapter5_test --gtest_brief=1
           --gtest_filter=Chapter5Scenario.GivenEitherVariantWithOnlineRatesThenTheorem51HoldsOnEveryExcursion)
  set_tests_properties(chapter5_relay_1000_seeds PROPERTIES ENVIRONMENT DWELL_RELAY_SEEDS=1000 TIMEOUT 900 LABELS long)
endif()
dwell_add_test(scenario_chapter2_planner_test SOURCES chapter2_planner_test.cpp DEPENDS dwell::scenario)
# The run directory replaced as a whole: staging, lock, swap (output_directory.hpp).
dwell_add_test(scenario_output_directory_test SOURCES output_directory_test.cpp DEPENDS dwell::scenario)
