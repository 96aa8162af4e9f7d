# Planning layer: paths g(x_d, t) and the switching / auxiliary trajectories
# (3-24), (4-20), (4-21), checked by laws (continuity, C¹ with smoother-step,
# analytic derivatives against central finite differences with seeded
# std::mt19937_64 samples, no allocation) and against Table 3-2. The feedback
# region is the regions layer's BallRegion (tests may use any layer).
dwell_add_test(planning_path_test SOURCES path_test.cpp DEPENDS dwell::planning)
dwell_add_test(planning_switching_trajectory_test SOURCES switching_trajectory_test.cpp
  DEPENDS dwell::planning dwell::regions)
dwell_add_test(planning_bezier_path_test SOURCES bezier_path_test.cpp DEPENDS dwell::planning)
dwell_add_test(planning_visibility_plan_test SOURCES visibility_plan_test.cpp DEPENDS dwell::planning dwell::regions)
