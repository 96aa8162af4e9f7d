# Section 5.5's relay alone: it flies excursions from F (a disc of radius 0.6 m) to a point on the
# explorer's path (the circle of radius 1.8 m) and back, learning its unknown drift with a tanh network
# and integral concurrent learning (5-23)-(5-29); Theorem 5.1's budgets (5-15) with (5-46) grow as the
# bound on the weight error shrinks. Given by the text: F, d_bar_r, k_r, epsilon, W_bar, k_CL, the tanh
# basis, e_tilde_I, e_tilde_M. Not given, chosen in docs/FIDELITY.md ("Chapter 5: the relay"): the true
# drift (here in the span of the basis), L, A and b (seeded), Gamma, N, dt, lambda_bar and the timing.
name: ch5-relay-learning
description: "Section 5.5: the relay learns a drift in its basis' span (5-29); Theorem 5.1 budgets (5-46) grow"
design: chapter5-relay
duration_s: 120
seed: 1
timing:
  control_period_s: 0.01        # 100 Hz, the sensor too
  plant_integrator: rk4
plant:
  drift: network                 # f_r = W^T sigma(x), sigma the relay's own basis (the simulator's W)
  variant: in_span
  weight_norm: 0.015             # |W|_F
initial:
  x: [0.0, 0.0, 0.0]
region:
  type: disc
  radius: 0.6
path:                            # the explorer's path: the excursion's target is its point at the time of arrival
  type: circle
  radius: 1.8
  angular_rate: 0.3              # x_int circles F at 0.48 m: the excitation while the relay waits in F
disturbance:
  kind: norm_bounded             # |d_r| <= d_bar_r = 0.01
  bound: 0.01
learning:
  neurons: 2                     # L; sigma in R^3 with the bias unit (docs/FIDELITY.md: why not 8 or 16)
  basis_seed: 2
  input_scale: 4.0
  bias_scale: 0.2
  gamma: 0.05                    # Gamma = 0.05 I3
  weight_bound: 2.0              # W_bar
  k_cl: 0.7
  stack_size: 20                 # N
  window_s: 1.0                  # dt
  excitation_threshold: 0.1      # lambda_bar
controller:
  k_r: 0.8                       # 0.8 I3
  epsilon: 0.01
dwell:
  condition: thm5.1
  etilde_I: 0.2
  etilde_M: 0.6
  relay_rates: online            # `printed`: the text's 6.97 s / 17.56 s
  exit_threshold: 0.1
planner:
  weights: [0.0, 0.3, 0.3, 0.4]
  intermediate_scale: 0.8
  min_inside_s: 3.0
  min_excursion_s: 2.0
  max_excursion_s: 20.0
output:
  record_every: 5                # 20 Hz in timeseries.csv
