# Section 3.7 experiment (quadcopter, simulated as a single integrator):
# Theorem 3.1's minimum dwell and Remark 3.1's maximum dwell.
# k1 = 0.4, k2 = 0.6, d_bar = 0.035; bounds on ||z||: 0.9 (max) and 0.14 (threshold).
# V_sigma = 1/2 ||z||^2 by (3-13)-(3-15): V_M = 0.405, V_T = 0.0098 (see docs/FIDELITY.md).
condition: rem3.1
k1: 0.4
k2: 0.6
c: 0
d_bar: 0.035
V_M: 0.405
V_T: 0.0098
