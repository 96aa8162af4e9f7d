# tests of the control layer
dwell_add_test(control_holonomic_tracking_test
  SOURCES holonomic_tracking_test.cpp
  DEPENDS dwell::control dwell_test_support)
dwell_add_test(control_generalized_tracking_test
  SOURCES generalized_tracking_test.cpp
  DEPENDS dwell::control dwell_test_support)
dwell_add_test(control_unicycle_tracking_test OPTIMIZED
  SOURCES unicycle_tracking_test.cpp
  DEPENDS dwell::control Boost::headers)
# Replaces the global allocation functions: its own executable.
dwell_add_test(control_no_allocation_test
  SOURCES no_allocation_test.cpp
  DEPENDS dwell::control dwell_test_support)
# An experiment kept as a test: §2.4's loop at 1, 10 and 100 kHz (prints a table).
dwell_add_test(control_unicycle_stiffness_test OPTIMIZED COST 13
  SOURCES unicycle_stiffness_test.cpp
  DEPENDS dwell::control dwell::estimation dwell::sim Boost::headers)
# The chapter 5 explorer's law; the closed loop on §5.5's circle (planning::CirclePath) by Boost.Odeint.
dwell_add_test(control_explorer_tracking_test
  SOURCES explorer_tracking_test.cpp
  DEPENDS dwell::control dwell::planning Boost::headers)
