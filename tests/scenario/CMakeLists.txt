dwell_add_test(scenario_test SOURCES scenario_test.cpp yaml_reader_test.cpp DEPENDS dwell::scenario)
dwell_add_test(sweep_test SOURCES sweep_test.cpp DEPENDS dwell::scenario dwell_cli)
target_compile_definitions(scenario_test PRIVATE DWELL_SCENARIOS_DOC="${PROJECT_SOURCE_DIR}/docs/SCENARIOS.md")
dwell_add_test(scenario_chapter2_test SOURCES chapter2_scenario_test.cpp DEPENDS dwell::scenario)
# chapter 5's relay scenarios (the §5.5 test setup compiled with it, to check the built-ins keep it)
dwell_add_test(scenario_chapter5_test SOURCES chapter5_scenario_test.cpp ../support/relay_setup.cpp
  DEPENDS dwell::scenario dwell::learning)
dwell_add_test(scenario_chapter2_planner_test SOURCES chapter2_planner_test.cpp DEPENDS dwell::scenario)
# The run directory replaced as a whole: staging, lock, swap (output_directory.hpp).
dwell_add_test(scenario_output_directory_test SOURCES output_directory_test.cpp DEPENDS dwell::scenario)
