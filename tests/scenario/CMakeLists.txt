dwell_add_test(scenario_test SOURCES scenario_test.cpp yaml_reader_test.cpp DEPENDS dwell::scenario)
