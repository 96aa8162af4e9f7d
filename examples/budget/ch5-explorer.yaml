# Section 5.5 experiment, exploring UGV: V_e_tilde = ||e_tilde_e|| (Section 5.4.2),
# so delta_e^u = d_bar_e = 0.0067 and Remark 5.1 (no drift) applies.
# e_tilde_e,M = 0.4, e_tilde_r,I = 0.2. The dissertation reports 30.0 s.
condition: rem5.1
delta_e_u: 0.0067
V_eM: 0.4
V_rI: 0.2
