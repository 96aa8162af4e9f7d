# tests of the learning layer: basis (5-23), network (5-24), history stack and update law (5-29)
dwell_add_test(learning_basis_test
  SOURCES basis_test.cpp
  DEPENDS dwell::learning)
dwell_add_test(learning_history_stack_test
  SOURCES history_stack_test.cpp
  DEPENDS dwell::learning)
dwell_add_test(learning_update_law_test
  SOURCES update_law_test.cpp
  DEPENDS dwell::learning)
dwell_add_test(learning_validation_test
  SOURCES validation_test.cpp
  DEPENDS dwell::learning)
# Replaces the global allocation functions: its own executable.
dwell_add_test(learning_no_allocation_test
  SOURCES no_allocation_test.cpp
  DEPENDS dwell::learning)
