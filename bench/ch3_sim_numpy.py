#!/usr/bin/python3
"""Speed baseline: the ch3-sim closed loop (dissertation §3.6) in plain numpy.

The same sampled-data loop as `dwell run ch3-sim`, written the way one would
write it directly in numpy, to measure what the C++ library buys:

  plant     x' = 0.5 x + v + d, d ~ U[0, 0.06]^3 redrawn every tick, v and d
            held over the tick; fixed-step RK4 with one 1 ms step per tick
            (as dwell with timing.plant_integrator=rk4; dwell's default is
            adaptive Dormand-Prince 5(4) with dense output: more work per tick)
  sensor    a measurement of x at every tick at which x is in F (disc r = 1)
  estimator observer (3-5)-(3-6) in F: x_hat' = f(x_hat) + v + v_r,
            v_r = k2 e_tilde + d_bar sgn(e_tilde) computed at the tick and held
            over it (k2 = 3, d_bar = 0.06); predictor (3-7) outside; RK4, 1 step
  controller (3-10): v = x_sigma' - f(x_hat) - k1 (x_hat - x_sigma) [- v_r in F], k1 = 3
  budget    Theorem 3.1: lambda_s = 2 min(k1, k2 - c) = 5, lambda_u = 2c + 1 = 2,
            delta = d_bar_2^2 / 2 with d_bar_2 = 0.06 sqrt(3); (3-16) at each
            entry, (3-17) when the planner leaves, (3-22) while outside;
            V_M = 0.2025, V_T = 1e-4
  planner   switching trajectory (3-24) with smoother-step (3-23), weights
            0/0.3/0.4/0.3, circle path r = 2 at pi/5 rad/s, x_b = boundary
            projection of the path point, cushion x_eps = x_b - 0.9 x_b/|x_b|
            (depth 2 sqrt(V_M)), inside phase lasts max(dt_a, 0.05 s)
  supervisor the cycle of dwell's Supervisor::Step (entry = first measurement
            after a denied spell, inside phase once the return partition is
            over, leave when V <= V_T, excursion begun at the last measurement
            when feedback is lost early)

It is a baseline for speed: the arithmetic per tick is the same as dwell's,
not the random numbers (numpy's generator), so the metrics come out close to,
not equal to, `dwell run ch3-sim` (mean max dwell 2.16 s). Crossing times for
the physical spells are interpolated linearly between ticks.

Usage: /usr/bin/python3 bench/ch3_sim_numpy.py [--duration S] [--repeat R] [--json]
Prints simulated seconds per wall-clock second (best of R runs; per CPU
second of the process too, steadier on a shared machine).
"""

import argparse
import json
import math
import sys
import time

import numpy as np

# ---- scenario ch3-sim ----------------------------------------------------------
N = 3
A = 0.5                     # f(x) = A x, A = 0.5 I3
C_LIPSCHITZ = 0.5           # ||A||_2
K1 = 3.0                    # (3-10)
K2 = 3.0                    # (3-6)
D_LOW, D_HIGH = 0.0, 0.06   # d ~ U[0, 0.06] per component
D_BAR_COMPONENT = 0.06      # sgn term: per-component bound
D_BAR_2 = 0.06 * math.sqrt(3.0)  # growth of the estimation error: Euclidean bound
V_M, V_T = 0.2025, 1e-4
T = 1e-3                    # control period
DURATION = 30.0
X0 = np.array([0.1, 0.2, 0.0])
X_HAT0 = np.array([0.2, 0.3, math.pi / 6])
REGION_R = 1.0              # disc on components 0, 1 about the origin
PATH_R, OMEGA = 2.0, math.pi / 5
WEIGHTS = (0.0, 0.3, 0.4, 0.3)
CUSHION = 2.0 * math.sqrt(V_M)   # 0.9
ALPHA = 0.05                # minimum inside duration (Remark 3.3)
TIMEOUT = 1.5 * T           # feedback while the newest measurement is at most this old

# Theorem 3.1 rates (3-19), (3-20)
LAMBDA_S = 2.0 * min(K1, K2 - C_LIPSCHITZ)
LAMBDA_U = 2.0 * C_LIPSCHITZ + 1.0
DELTA = 0.5 * D_BAR_2 ** 2

CUMULATIVE = np.cumsum(WEIGHTS) / sum(WEIGHTS)

# phases
IDLE, INSIDE, AWAITING_EXIT, U0, U1, U2, U3, AT_CUSHION = range(8)
# schedule modes
S_IDLE, S_INSIDE, S_EXCURSION = range(3)


def norm(v):
    return math.sqrt(v @ v)


# ---- Theorem 3.1 ---------------------------------------------------------------
def min_dwell(V):  # (3-16)
    return 0.0 if V <= V_T else math.log(V / V_T) / LAMBDA_S


def max_dwell(V):  # (3-17)
    if V >= V_M:
        return 0.0
    return math.log1p(LAMBDA_U * (V_M - V) / (LAMBDA_U * V + DELTA)) / LAMBDA_U


def worst_case_bound(V0, tau):  # (3-22)
    return V0 * math.exp(LAMBDA_U * tau) + DELTA * math.expm1(LAMBDA_U * tau) / LAMBDA_U


# ---- switching trajectory (3-24) ------------------------------------------------
def smootherstep(r):  # (3-23)
    r = min(max(r, 0.0), 1.0)
    return r * r * r * (r * (6.0 * r - 15.0) + 10.0)


def smootherstep_slope(r):
    if r <= 0.0 or r >= 1.0:
        return 0.0
    s = r * (r - 1.0)
    return 30.0 * s * s


def blend(rho, rho_rate, q, q_dot, r, r_dot):
    """H(S, q, r) = S q + (1 - S) r and its time derivative."""
    s = smootherstep(rho)
    s_rate = smootherstep_slope(rho) * rho_rate
    return s * q + (1.0 - s) * r, s_rate * (q - r) + s * q_dot + (1.0 - s) * r_dot


def tangential(u_hat, scale, u_dot):
    return scale * (u_dot - u_hat * (u_hat @ u_dot))


def reference_points(t):
    """g, x_b (boundary projection of g), x_eps (cushion), and derivatives."""
    ph = OMEGA * t
    c, s = math.cos(ph), math.sin(ph)
    g = np.array([PATH_R * c, PATH_R * s, 0.0])
    g_dot = np.array([-PATH_R * OMEGA * s, PATH_R * OMEGA * c, 0.0])
    u = g[:2]
    nu = norm(u)
    u_hat = u / nu
    x_b = g.copy()
    x_b_dot = g_dot.copy()
    x_b[:2] = REGION_R * u_hat
    x_b_dot[:2] = tangential(u_hat, REGION_R / nu, g_dot[:2])
    ub = x_b[:2]
    nb = norm(ub)
    ub_hat = ub / nb
    x_eps = x_b.copy()
    x_eps_dot = x_b_dot.copy()
    x_eps[:2] += -CUSHION * ub_hat
    x_eps_dot[:2] += tangential(ub_hat, -CUSHION / nb, x_b_dot[:2])
    return g, g_dot, x_b, x_b_dot, x_eps, x_eps_dot   # x_int = x_b


class Schedule:
    def __init__(self):
        self.mode = S_IDLE
        self.inside_start = 0.0
        self.inside_duration = 0.0
        self.bounds = np.zeros(5)


def evaluate(t, sch):
    """x_sigma, x_sigma_dot, phase at t (3-24)."""
    g, g_dot, x_b, x_b_dot, x_eps, x_eps_dot = reference_points(t)
    if sch.mode == S_IDLE:
        return x_eps, x_eps_dot, IDLE
    if sch.mode == S_INSIDE:
        elapsed = max(t - sch.inside_start, 0.0)
        if not elapsed < sch.inside_duration:
            return x_b, x_b_dot, AWAITING_EXIT
        rate = 1.0 / sch.inside_duration
        x, xd = blend(elapsed * rate, rate, x_b, x_b_dot, x_eps, x_eps_dot)
        return x, xd, INSIDE
    b = sch.bounds
    tc = max(t, b[0])
    if not tc < b[4]:
        return x_eps, x_eps_dot, AT_CUSHION
    j = 3
    while tc < b[j]:
        j -= 1
    span = 1.0 / (b[j + 1] - b[j])
    rho = min((tc - b[j]) * span, 1.0)
    rate = 0.0 if t < b[0] else span
    if j == 0:
        return x_b, x_b_dot, U0
    if j == 1:
        x, xd = blend(rho, rate, g, g_dot, x_b, x_b_dot)
        return x, xd, U1
    if j == 2:
        return g, g_dot, U2
    x, xd = blend(rho, rate, x_eps, x_eps_dot, g, g_dot)
    return x, xd, U3


# ---- integration -----------------------------------------------------------------
def rk4_held(x, u, h):
    """One RK4 step of x' = A x + u, u held."""
    k1 = A * x + u
    k2 = A * (x + 0.5 * h * k1) + u
    k3 = A * (x + 0.5 * h * k2) + u
    k4 = A * (x + h * k3) + u
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


# ---- the closed loop ---------------------------------------------------------------
def simulate(duration=DURATION, seed=1):
    ticks = int(round(duration / T))
    rng = np.random.default_rng(seed)
    disturbances = rng.uniform(D_LOW, D_HIGH, size=(ticks + 1, N))
    series = np.empty((ticks + 1, 1 + 4 * N + 6))   # t, x, x_hat, x_sigma, v, mode, V, |e|, bound, budget, phase

    x = X0.copy()
    # supervisor state
    x_hat = X_HAT0.copy()
    est_time = 0.0
    est_available = False
    v_r = np.zeros(N)
    e_tilde_norm = 0.0
    v_prev = np.zeros(N)
    sch = Schedule()
    feedback_mode = False          # Reset: denied until the first measurement (t_1^a)
    have_measurement = False
    last_measurement = 0.0
    inside_pending = False
    last_meas_errors = (0.0, 0.0, 0.0)   # e, e_hat, e_tilde
    exit_errors = (0.0, 0.0, 0.0)
    min_dwell_s = 0.0
    max_dwell_s = 0.0
    last_entry = 0.0
    excursion_start = 0.0
    y = np.zeros(N)
    plans = []
    # metrics
    peak_V = 0.0
    inside = True
    crossings = []

    for k in range(ticks + 1):
        t = k * T
        w = norm(x[:2]) - REGION_R
        measured = w <= 0.0

        # ---- Supervisor::Step --------------------------------------------------
        # 1. x_hat over the last period, command (and v_r) held
        if t > est_time:
            u = v_prev + v_r if est_available else v_prev
            x_hat = rk4_held(x_hat, u, t - est_time)
            est_time = t
        # 2. measurement: observer correction
        if measured:
            y = x.copy()
            have_measurement = True
            last_measurement = t
            est_available = True
            e_tilde = y - x_hat
            e_tilde_norm = norm(e_tilde)
            v_r = K2 * e_tilde + D_BAR_COMPONENT * np.sign(e_tilde)   # (3-6)
        else:
            est_available = False
            v_r = np.zeros(N)
        x_sigma, x_sigma_dot, phase = evaluate(t, sch)
        if measured:
            last_meas_errors = (norm(y - x_sigma), norm(x_hat - x_sigma), e_tilde_norm)
        # 3. mode
        feedback = have_measurement and t - last_measurement <= TIMEOUT
        previous = feedback_mode
        feedback_mode = feedback
        if feedback and not previous:               # entry t_a: (3-16)
            last_entry = t
            _, eh, et = last_meas_errors
            min_dwell_s = min_dwell(0.5 * (eh * eh + et * et))
            inside_pending = True
        # 4. planner (x_sigma evaluated once per tick, again only if the schedule changed: as dwell's Step)
        begin = None
        replanned = False
        if inside_pending and feedback and phase in (AT_CUSHION, IDLE):
            replanned = True
            sch.mode = S_INSIDE
            sch.inside_start = t
            sch.inside_duration = max(max(0.0, min_dwell_s - (t - last_entry)), ALPHA)
            inside_pending = False
        elif phase == AWAITING_EXIT and feedback and measured:
            errors = (norm(y - x_sigma), norm(x_hat - x_sigma), e_tilde_norm)
            if 0.5 * (errors[1] ** 2 + errors[2] ** 2) <= V_T:
                begin = (errors, 0.0)
        elif not feedback and phase in (INSIDE, AWAITING_EXIT):
            inside_pending = False
            begin = (last_meas_errors, t - last_measurement)
        if begin is not None:                        # (3-17)
            errors, already = begin
            budget = max_dwell(0.5 * (errors[1] ** 2 + errors[2] ** 2)) - already
            dt_u = max(budget, 1e-6)
            sch.mode = S_EXCURSION
            sch.bounds[0] = t
            sch.bounds[1:4] = t + CUMULATIVE[:3] * dt_u
            sch.bounds[4] = t + dt_u
            max_dwell_s = budget
            exit_errors = errors
            excursion_start = t - already
            plans.append((budget, min_dwell_s, excursion_start))
            replanned = True
        if replanned:
            x_sigma, x_sigma_dot, phase = evaluate(t, sch)
        # 5. controller (3-10)
        e1 = x_hat - x_sigma
        v = x_sigma_dot - A * x_hat - K1 * e1
        if est_available:
            v = v - v_r
        v_prev = v
        # 6. status
        e_hat = norm(e1)
        e_tilde_s = e_tilde_norm if measured else last_meas_errors[2]
        V_est = 0.5 * (e_hat * e_hat + e_tilde_s * e_tilde_s)
        if sch.mode == S_EXCURSION and not (feedback and phase == AT_CUSHION):
            elapsed = t - excursion_start
            budget_left = max_dwell_s - elapsed
            _, eh, et = exit_errors
            bound = V_est if feedback else worst_case_bound(0.5 * (eh * eh + et * et), elapsed)
        else:
            budget_left = max(0.0, min_dwell_s - (t - last_entry))
            bound = V_est

        # ---- simulator: true errors, record -------------------------------------
        e_true = norm(x - x_sigma)
        e_tilde_true = norm(x - x_hat)
        V = 0.5 * (e_hat * e_hat + e_tilde_true * e_tilde_true)
        peak_V = max(peak_V, V)
        row = series[k]
        row[0] = t
        row[1:1 + N] = x
        row[1 + N:1 + 2 * N] = x_hat
        row[1 + 2 * N:1 + 3 * N] = x_sigma
        row[1 + 3 * N:1 + 4 * N] = v
        row[1 + 4 * N:] = (0.0 if feedback else 1.0, V, e_true, bound, budget_left, phase)
        if k == ticks:
            break

        # ---- plant over [t, t + T], v and d held ----------------------------------
        x = rk4_held(x, v + disturbances[k], T)
        w_next = norm(x[:2]) - REGION_R
        if (w_next <= 0.0) != inside:
            crossings.append((t + T * crossing_fraction(w, w_next), w_next <= 0.0))
            inside = w_next <= 0.0

    # ---- metrics ------------------------------------------------------------------
    spells = []   # [exit, entry) outside F
    exit_time = None
    for when, entering in crossings:
        if not entering:
            exit_time = when
        elif exit_time is not None:
            spells.append((exit_time, when))
            exit_time = None
    # As dwell's cycle analysis: per excursion, the longest spell whose exit lies
    # in its window (start less the detection lag, to the next start); grazes ignored.
    lag = TIMEOUT + T
    outside = []
    for i, plan in enumerate(plans):
        lo = plan[2] - lag
        hi = plans[i + 1][2] - lag if i + 1 < len(plans) else math.inf
        lengths = [b - a for a, b in spells if lo <= a < hi]
        if lengths:
            outside.append(max(lengths))
    return {
        "ticks": ticks + 1,
        "simulated_s": ticks * T,
        "excursions": len(plans),
        "mean_max_dwell_s": float(np.mean([p[0] for p in plans])) if plans else 0.0,
        "mean_min_dwell_s": float(np.mean([p[1] for p in plans])) if plans else 0.0,
        "mean_outside_s": float(np.mean(outside)) if outside else 0.0,
        "peak_V": peak_V,
        "checksum": float(series[:, 1:1 + N].sum()),
    }


def crossing_fraction(w0, w1):
    """Fraction of the tick at which the witness crosses 0 (linear interpolation)."""
    return w0 / (w0 - w1) if w0 != w1 else 1.0


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--duration", type=float, default=DURATION, help="simulated seconds (default 30)")
    p.add_argument("--repeat", type=int, default=1, help="runs; the fastest is reported")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    a = p.parse_args(argv)
    best = best_cpu = math.inf
    metrics = None
    for _ in range(a.repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        metrics = simulate(a.duration)
        best_cpu = min(best_cpu, time.process_time() - start_cpu)
        best = min(best, time.perf_counter() - start)
    metrics["wall_s"] = best
    metrics["cpu_s"] = best_cpu
    metrics["sim_s_per_s"] = metrics["simulated_s"] / best
    metrics["sim_s_per_cpu_s"] = metrics["simulated_s"] / best_cpu
    metrics["ns_per_tick"] = 1e9 * best / metrics["ticks"]
    if a.json:
        print(json.dumps(metrics))
    else:
        print(f"ch3-sim in numpy {np.__version__}: {metrics['simulated_s']:g} s simulated in {best:.3f} s wall "
              f"(best of {a.repeat})")
        print(f"  sim_s_per_s       {metrics['sim_s_per_s']:.2f}   (per CPU second: {metrics['sim_s_per_cpu_s']:.2f})")
        print(f"  us per tick       {metrics['ns_per_tick'] / 1e3:.1f}")
        print(f"  excursions        {metrics['excursions']}")
        print(f"  mean max dwell    {metrics['mean_max_dwell_s']:.3f} s   (dwell run ch3-sim: 2.16 s)")
        print(f"  mean min dwell    {metrics['mean_min_dwell_s']:.3f} s   (dwell run ch3-sim: 1.02 s)")
        print(f"  mean time outside {metrics['mean_outside_s']:.3f} s   (dwell run ch3-sim: 1.84 s)")
        print(f"  peak V            {metrics['peak_V']:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
