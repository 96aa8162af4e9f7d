# Section 2.4's simulation: a unicycle (2-1) tracks one cubic Bézier from q = 0 to the goal (3, 1, -pi)
# while a landmark leaves and re-enters its camera's view. The text gives neither the landmark nor the
# rate nor V_M, V_T, c: the choices below are docs/FIDELITY.md's (chapter 2). 10 kHz is the cheapest rate
# at which the printed loop stays finite with the sgn term off in (2-28); at the text's 1 kHz it diverges.
name: ch2-sim
description: "Section 2.4: unicycle, Dixon controller (2-9)-(2-25), observer (2-7)/(2-28) and predictor (2-8), Theorem 2.1"
design: chapter2
duration_s: 12
seed: 2018
timing:
  control_period_s: 1.0e-4      # 10 kHz (docs/FIDELITY.md, "The stiffness of section 2.4 as printed")
  plant_integrator: rk4
  plant_substeps: 4
plant:
  kind: unicycle                 # kinematic: no slip, lag or limits
initial:
  x: [0.0, 0.0, 0.0]
  x_hat: [0.0, 0.3, 0.0]
region:
  type: field_of_view
  landmark_x_m: 1.5              # not given by the text: seen at the start, lost abreast, seen again on the way back
  landmark_y_m: 0.6
  viewing_angle_rad: 1.0471975511965976   # pi/3, the full angle (+-pi/6)
path:
  type: bezier
  segments:
    - control_points: [[0, 0], [1.5, 0], [4.5, 1], [3, 1]]   # heading 0 at the start, +pi (= -pi) at the goal
      duration_s: 10
disturbance:                     # d ~ N(0, 0.5) per component, truncated at +-1.5, held 1 ms
  kind: truncated_normal
  sigma: 0.7071067811865476
  bound: 1.5
  period_s: 1.0e-3
controller:                      # section 2.4's gains; z_d(0) = (0.01, 0.01) scaled to delta_d(0) (2-22)
  k1: 10
  k2: 10
  alpha0: 2
  alpha1: 1
  epsilon1: 0.01
  z_d0: [0.01, 0.01]
  z_d0_mode: rescale
estimator:
  k3: 20
  d_bar: 0                       # the sgn term of (2-28) off: with it the loop chatters (docs/FIDELITY.md)
  substeps: 4
dwell:
  condition: thm2.1
  lipschitz: 1.0                 # c of (2-38): the path's speed scale; NOT a bound on |v1| here (docs/FIDELITY.md)
  V_M: 100
  V_T: 0.05
output:
  record_every: 100              # 100 Hz in timeseries.csv
