# Section 3.7 experiment, simulated: the quadcopter is modelled (and here also
# simulated) as a single integrator q' = u + d, ||d|| <= 0.035.
name: ch3-quadcopter
description: "Section 3.7: quadcopter as a single integrator, high-gain observer, Remark 3.1, x_int = 0.7 x_b"
state_dim: 4            # x, y, z (m), yaw (rad)
duration_s: 185
seed: 1
timing:
  control_period_s: 0.01
plant:
  drift: zero
initial:
  x: [0.0, 0.0, 0.0, 0.0]
  x_hat: [0.0, 0.0, 0.0, 0.0]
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
  constant: [0, 0, 0, 0]
estimator:
  form: high_gain       # footnote 1 of chapter 3
  gain: 0.6             # k2 = 0.6 I4
  epsilon: 0.1
controller:
  gain: 0.4             # k1 = 0.4 I4
dwell:
  condition: rem3.1     # single integrator: Remark 3.1's maximum dwell
  e_M: 0.9              # bounds of Section 3.7 (0.9 m, 0.14 m)
  e_T: 0.14
  bound_mapping: e      # V = (b/2)^2, as Section 3.6's V_M = 0.2025; docs/FIDELITY.md
planner:
  min_inside_s: 2.0     # alpha of Remark 3.3: the cushion-to-x_int traverse takes >= 2 s (~0.3 m/s, the path's speed)
  weights: [0, 0.4, 0.2, 0.4]
  intermediate_scale: 0.7   # x_int = 0.7 x_b replaces x_b in (3-24)
disturbance:               # a slowly varying push (wind, odometry bias): redrawn every 5 s
  kind: norm_bounded
  period_s: 5
  bound: 0.035
