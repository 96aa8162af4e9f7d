# Section 4.6 experiment with the reset map x_hat <- x on entry: single
# integrator (Remark 4.2) with e_hat(t_u) = e_tilde(t_u) = 0, no minimum dwell.
# The dissertation reports 18.00 s outside F.
condition: rem4.2-reset
d_bar: 0.05
e_M: 0.9
