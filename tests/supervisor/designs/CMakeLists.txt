# tests of the chapter 5 explorer design (src/supervisor/designs/explorer_design.cpp), driven through
# the Supervisor by hand; replaces the allocation functions: its own executable.
dwell_add_test(supervisor_explorer_design_test SOURCES explorer_design_test.cpp
  DEPENDS dwell::supervisor dwell::theory dwell::planning dwell::sim Boost::headers)
