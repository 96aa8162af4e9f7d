# tests of the sim layer: the true plant against analytic solutions, the
# seeded disturbance and sensor streams and the stream seeds per agent, the
# recorder's columns, the cycle analysis on hand-made runs, the closed loop on
# the built-in scenarios (built through the scenario layer; tests may use any
# layer) and the run directory.
dwell_add_test(sim_plant_test SOURCES plant_test.cpp DEPENDS dwell::sim dwell::models dwell::regions)
dwell_add_test(sim_disturbance_test SOURCES disturbance_test.cpp DEPENDS dwell::sim)
dwell_add_test(sim_sensor_test SOURCES sensor_test.cpp DEPENDS dwell::sim dwell::regions)
dwell_add_test(sim_simulation_test SOURCES simulation_test.cpp DEPENDS dwell::sim dwell::scenario)
dwell_add_test(sim_run_output_test SOURCES run_output_test.cpp DEPENDS dwell::sim dwell::scenario)
dwell_add_test(sim_random_test SOURCES random_test.cpp DEPENDS dwell::sim dwell::regions)
dwell_add_test(sim_recorder_test SOURCES recorder_test.cpp DEPENDS dwell::sim dwell::scenario)
dwell_add_test(sim_cycle_analysis_test SOURCES cycle_analysis_test.cpp DEPENDS dwell::sim)
dwell_add_test(sim_unicycle_plant_test SOURCES unicycle_plant_test.cpp DEPENDS dwell::sim dwell::models dwell::regions)
dwell_add_test(sim_unicycle_simulation_test SOURCES unicycle_simulation_test.cpp DEPENDS dwell::sim dwell::supervisor dwell::regions dwell::planning)
# chapter 5's relay through the loop, loaded from its built-in scenarios
dwell_add_test(sim_relay_simulation_test SOURCES relay_simulation_test.cpp
  DEPENDS dwell::sim dwell::scenario dwell::supervisor dwell::learning)
