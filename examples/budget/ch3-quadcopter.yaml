# Section 3.7 experiment (quadcopter, simulated as a single integrator):
# Theorem 3.1's minimum dwell and Remark 3.1's maximum dwell, worst case
# (V at entry = V_M, V at exit = V_T).
# k1 = 0.4, k2 = 0.6, d_bar = 0.035; bounds on the error: 0.9 (max) and 0.14 (threshold).
# The bounds read as the built-in scenario ch3-quadcopter reads them (its default
# dwell.bound_mapping: e, V = (b/2)^2, as Section 3.6's V_M = 0.2025):
# V_M = 0.2025, V_T = 0.0049. The other reading, V_sigma = 1/2 ||z||^2 (3-13)-(3-15),
# is the example ch3-quadcopter-z (docs/FIDELITY.md, "bound_mapping").
condition: rem3.1
k1: 0.4
k2: 0.6
c: 0
d_bar: 0.035
V_M: 0.2025
V_T: 0.0049
