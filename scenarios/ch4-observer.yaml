# Section 4.6 experiment with the observer (4-18)-(4-19), simulated: single integrator, d_bar = 0.05.
name: ch4-observer
description: "Section 4.6: generalised controller (4-17), observer (4-18)-(4-19), auxiliary trajectory (4-20), Remark 4.2"
state_dim: 3            # x, y, z (m)
duration_s: 120
seed: 1
timing:
  control_period_s: 0.01
plant:
  drift: zero
initial:
  x: [0.0, 0.0, 0.0]
  x_hat: [0.0, 0.0, 0.0]
region:
  type: disc
  components: [0, 1]
  center: [0, 0]
  radius: 1.0
path:
  type: circle
  components: [0, 1]
  center: [0, 0]
  radius: 1.5
  angular_rate: 0.20943951023931953       # pi/15 rad/s
  constant: [0, 0, 0]
estimator:
  form: sliding_mode
  gain: 4               # k_etilde = 4 I3 (4-19)
controller:
  gain: 0.4             # k = 0.4 I3 (4-17)
  epsilon: 0.02
dwell:
  condition: rem4.2
  e_M: 0.9
  ehat_T: 0.14
planner:
  min_inside_s: 2.0     # alpha of Remark 3.3: the cushion-to-x_int traverse takes >= 2 s (~0.3 m/s, the path's speed)
  weights: [0, 0.4, 0.3, 0.3]
disturbance:               # a slowly varying push (wind, odometry bias): redrawn every 5 s
  kind: norm_bounded
  period_s: 5
  bound: 0.05
