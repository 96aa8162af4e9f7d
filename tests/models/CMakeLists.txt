# tests of the models layer
dwell_add_test(drift_test SOURCES drift_test.cpp DEPENDS dwell::models)
dwell_add_test(input_map_test SOURCES input_map_test.cpp DEPENDS dwell::models)
dwell_add_test(dynamics_test SOURCES dynamics_test.cpp DEPENDS dwell::models)
