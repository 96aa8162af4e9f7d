# Chapter 2 inside Theorem 2.1's hypotheses (issue 12's ch2-certified): the unicycle of ch2-sim with gentler
# gains, a base whose speed limit v_max = 0.8 m/s is the c of lambda_u = 2c + 1 (2-38) (dwell.lipschitz: auto)
# and that the commands never reach, a disturbance of 0.05 m/s (d_bar = 0.05: eps = d_bar^2 / 2), and a path
# that swerves four times so that the landmark, 14 m ahead, leaves the camera's view for 1.7-2.1 s each time,
# inside the 2.67 s of (2-36) that the run computes from its measured V_sigma(t_u) (about 2e-5). The check at
# load assumes the worst case V_sigma(t_u) = V_T = 0.005, whose (2-36) is 1.74 s: it reports 3 of 4 losses over
# (`--check-only` exits 5); `--set dwell.V_T=0.0016` certifies all four at load (docs/FIDELITY.md).
# docs/VALIDATION.md: 1000 seeds, 0 violations; a narrower camera (0.9 rad) makes every loss late (the negative
# control).
name: ch2-certified
description: "Chapter 2 within Theorem 2.1: a base under its speed limit, d_bar = 0.05, four short losses of the landmark"
design: chapter2
duration_s: 40
seed: 1
timing:
  control_period_s: 1.0e-3
  plant_integrator: rk4
  plant_substeps: 2
plant:
  kind: unicycle
  max_linear_mps: 0.8            # c of (2-38) (dwell.lipschitz: auto); the commands stay below it
  max_angular_radps: 3.141592653589793
initial:
  x: [0.0, 0.0, 0.0]
  x_hat: [0.0, 0.0, 0.0]
region:
  type: field_of_view
  landmark_x_m: 14.0
  landmark_y_m: -0.3
  viewing_angle_rad: 1.2         # full angle (+-0.6 rad)
path:
  type: bezier
  segments:                      # swerve down, straight, swerve up, straight, twice; joined C1
    - control_points: [[0, 0], [0.5, 0], [1, -0.8], [1.5, -0.8]]
      duration_s: 5
    - control_points: [[1.5, -0.8], [2, -0.8], [2.5, -0.8], [3, -0.8]]
      duration_s: 5
    - control_points: [[3, -0.8], [3.5, -0.8], [4, 0], [4.5, 0]]
      duration_s: 5
    - control_points: [[4.5, 0], [5, 0], [5.5, 0], [6, 0]]
      duration_s: 5
    - control_points: [[6, 0], [6.5, 0], [7, -0.8], [7.5, -0.8]]
      duration_s: 5
    - control_points: [[7.5, -0.8], [8, -0.8], [8.5, -0.8], [9, -0.8]]
      duration_s: 5
    - control_points: [[9, -0.8], [9.5, -0.8], [10, 0], [10.5, 0]]
      duration_s: 5
    - control_points: [[10.5, 0], [11, 0], [11.5, 0], [12, 0]]
      duration_s: 5
disturbance:
  kind: norm_bounded
  bound: 0.05
controller:
  k1: 2
  k2: 2
  alpha0: 0.3
  alpha1: 0.5
  epsilon1: 0.1
  z_d0: [1, 1]                   # a direction: scaled to delta_d(0) (2-22)
estimator:
  k3: 4
  d_bar: 0                       # no sgn term in (2-28)
dwell:                           # condition thm2.1, c = auto (v_max), d_bar = auto (0.05)
  V_M: 0.5
  V_T: 0.005
output:
  record_every: 10
