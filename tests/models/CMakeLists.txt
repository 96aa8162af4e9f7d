# tests of the models layer
dwell_add_test(drift_test SOURCES drift_test.cpp DEPENDS dwell::models)
