# Section 3.7 experiment as ch3-quadcopter, with the bounds on ||z|| read through
# V_sigma = 1/2 ||z||^2 (3-13)-(3-15): V_M = 1/2 0.9^2 = 0.405, V_T = 1/2 0.14^2 = 0.0098
# (the scenario's dwell.bound_mapping: z). Its cushion 2 sqrt(V_M) = 1.27 m does not fit
# the 1 m region of Section 3.7 (docs/FIDELITY.md, "bound_mapping"), which is why the
# scenario and the example ch3-quadcopter default to the other reading.
condition: rem3.1
k1: 0.4
k2: 0.6
c: 0
d_bar: 0.035
V_M: 0.405
V_T: 0.0098
