# Section 4.6 experiment with the reset map x_hat <- x on entry, simulated: single integrator, d_bar = 0.05.
name: ch4-reset
description: "Section 4.6: generalised controller (4-17), reset map on entry, auxiliary trajectory (4-21), Remark 4.2"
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
controller:
  gain: 0.4             # k = 0.4 I3 (4-17)
  epsilon: 0.02
dwell:
  condition: rem4.2-reset
  e_M: 0.9
planner:
  weights: [0, 0.4, 0.3, 0.3]
disturbance:               # a slowly varying push (wind, odometry bias): redrawn every 5 s
  kind: norm_bounded
  period_s: 5
  bound: 0.05
