# tests of the supervisor layer: the dwell-time policy against the theory
# layer, and the per-tick Supervisor driven by hand (no simulator). The
# supervisor test replaces the global allocation functions to count heap use
# inside Step(), so it is its own executable; it builds realistic
# configurations through the scenario layer (tests may use any layer).
dwell_add_test(supervisor_dwell_policy_test SOURCES dwell_policy_test.cpp DEPENDS dwell::supervisor dwell::theory)
dwell_add_test(supervisor_test SOURCES supervisor_test.cpp DEPENDS dwell::supervisor dwell::scenario)
dwell_add_test(supervisor_parts_test SOURCES supervisor_parts_test.cpp DEPENDS dwell::supervisor dwell::scenario)
dwell_add_test(supervisor_test_design_test SOURCES test_design_test.cpp DEPENDS dwell::supervisor dwell::scenario dwell::sim)
target_compile_definitions(supervisor_test_design_test PRIVATE DWELL_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")
dwell_add_test(supervisor_unicycle_design_test SOURCES unicycle_design_test.cpp DEPENDS dwell::supervisor dwell::theory)
# chapter 5's relay design (replaces the allocation functions: its own executable; the §5.5 setup
# compiled with it)
dwell_add_test(supervisor_relay_design_test SOURCES relay_design_test.cpp ../support/relay_setup.cpp
  DEPENDS dwell::supervisor dwell::sim dwell::learning dwell::regions dwell::planning)
