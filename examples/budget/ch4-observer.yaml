# Section 4.6 experiment with the observer (4-18)-(4-19): single integrator,
# so Remark 4.2's maximum dwell; Section 4.5 rates lambda_s = k = 0.4,
# lambda_etilde = k_etilde - c = 4. e_M = 0.9 m, ehat_T = 0.14 m, d_bar = 0.05.
condition: rem4.2
lambda_s: 0.4
lambda_etilde: 4
d_bar: 0.05
e_M: 0.9
ehat_T: 0.14
