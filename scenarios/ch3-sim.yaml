# Section 3.6 simulation: linear drift A = 0.5 I3, disturbance uniform in [0, 0.06] per component.
name: ch3-sim
description: "Section 3.6: holonomic agent with f = 0.5 x, sliding-mode observer, switching trajectory (3-24)"
state_dim: 3            # x, y (m) and a third state (rad); F and the path constrain x, y
duration_s: 30
seed: 1
timing:
  control_period_s: 0.001
plant:
  drift: linear
  A: 0.5                # A = 0.5 I3
initial:
  x: [0.1, 0.2, 0.0]
  x_hat: [0.2, 0.3, 0.5235987755982988]   # pi/6
region:
  type: disc
  components: [0, 1]
  center: [0, 0]
  radius: 1.0
path:
  type: circle
  components: [0, 1]
  center: [0, 0]
  radius: 2.0
  angular_rate: 0.6283185307179586        # pi/5 rad/s
  constant: [0, 0, 0]
estimator:
  form: sliding_mode
  gain: 3               # k2 = 3 I3 (3-6)
controller:
  gain: 3               # k1 = 3 I3 (3-10)
dwell:
  condition: thm3.1
  V_M: 0.2025           # from the bound 0.9 (Section 3.6); see docs/FIDELITY.md
  V_T: 1.0e-4           # from the threshold 0.02
planner:
  weights: [0, 0.3, 0.4, 0.3]
  blend: smootherstep
disturbance:
  kind: uniform
  low: [0, 0, 0]
  high: [0.06, 0.06, 0.06]
