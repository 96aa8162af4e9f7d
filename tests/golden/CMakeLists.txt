dwell_add_test(golden_test COST 17 SOURCES golden_test.cpp DEPENDS dwell::scenario)
target_compile_definitions(golden_test PRIVATE DWELL_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
