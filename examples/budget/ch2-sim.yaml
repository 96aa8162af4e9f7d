# Section 2.4 simulation: Theorem 2.1's minimum visibility dwell (2-35) and
# maximum loss-of-visibility dwell (2-36); k1 = k2 = 10, k3 = 20 (Section 2.4).
# d_bar = 1.5 sqrt(3): the Euclidean bound of the disturbance cut off at +-1.5
# per component. c = 1 m/s is a choice: the text defines no c and gives no speed
# limit (c = sup |v1|, see docs/FIDELITY.md). V_M = 100 and V_T = 0.05 are choices
# too (the text gives neither), those of the built-in scenario ch2-sim; the 2.6 s loss before the observer starts
# (Fig. 2-3) from V_sigma(0) = 0.2251 needs V_M >= 3294 with c = 1.
condition: thm2.1
k1: 10
k2: 10
k3: 20
c: 1
d_bar: 2.598076211353316
V_M: 100
V_T: 0.05
