# The built-in scenario ch2-certified (scenarios/ch2-certified.yaml): chapter 2
# inside Theorem 2.1's hypotheses. k1 = k2 = 2, k3 = 4, c = v_max = 0.8 m/s (the
# base's speed limit, which its commands never reach), d_bar = 0.05 m/s,
# V_M = 0.5, V_T = 0.005: every loss shorter than the maximum dwell (2-36) keeps
# V_sigma <= V_M (docs/VALIDATION.md: 1000 seeds, each loss 1.7-2.1 s).
condition: thm2.1
k1: 2
k2: 2
k3: 4
c: 0.8
d_bar: 0.05
V_M: 0.5
V_T: 0.005
