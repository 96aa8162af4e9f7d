"""The report's tables: summary metrics, dwell times per cycle, max-dwell partitions.

Pure data (lists of rows of strings), so the HTML and any later text output
share them. Driven by summary.json and cycles.csv.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, List, Optional, Sequence

import numpy as np

from .rundir import Run


@dataclass
class TableData:
    title: str
    header: List[str]
    rows: List[List[str]]
    footer: List[List[str]]
    note: str = ""
    numeric: Sequence[bool] = ()


def fmt_number(value: Any, digits: int = 4) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "—"
        if math.isinf(value):
            return "∞" if value > 0 else "−∞"
        if value == 0:
            return "0"
        if abs(value) >= 1e5 or abs(value) < 1e-3:
            return f"{value:.{digits - 1}e}"
        return f"{value:.{digits}g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(fmt_number(v, digits) for v in value) + "]"
    return str(value)


def _seconds(value: float) -> str:
    return "—" if value is None or not np.isfinite(value) or value < 0 else f"{value:.3f}"


# (key, label, unit) — unit "bq" means the bounded quantity's unit.
METRICS: List[tuple] = [
    ("excursions", "excursions begun (0: never left F, nothing tested)", ""),
    ("cycles", "cycles completed", ""),
    ("mean_max_dwell_s", "mean maximum dwell time (planned)", "s"),
    ("mean_min_dwell_s", "mean minimum dwell time (planned, every cycle)", "s"),
    ("mean_min_dwell_after_entry_s", "mean minimum dwell time (planned, cycles after the first)", "s"),
    ("planned_outside_inside_ratio", "planned max / min dwell ratio", ""),
    ("mean_outside_s", "mean time outside F", "s"),
    ("mean_inside_s", "mean time inside F", "s"),
    ("time_outside_inside_ratio", "time outside / inside ratio", ""),
    ("path_share_of_max_dwell", "share of the maximum dwell on the desired path", "%"),
    ("peak_e", "peak ‖e‖", "m"),
    ("rms_e", "RMS ‖e‖", "m"),
    ("peak_e_hat", "peak ‖ê‖", "m"),
    ("rms_e_hat", "RMS ‖ê‖", "m"),
    ("peak_e_tilde", "peak ‖ẽ‖", "m"),
    ("rms_e_tilde", "RMS ‖ẽ‖", "m"),
    ("peak_z", "peak ‖z‖", "m"),
    ("rms_z", "RMS ‖z‖", "m"),
    ("peak_V", "peak V_σ", "m²"),
    ("peak_bounded_value_outside", "peak bounded quantity outside F", "bq"),
    ("upper_bound", "upper bound", "bq"),
    ("threshold", "threshold", "bq"),
    ("peak_over_bound", "peak outside F / upper bound", "%"),
    ("bound_violation_ticks", "ticks over the bound", ""),
    ("bound_violation_cycles", "cycles over the bound", ""),
    ("threshold_violations", "budgets started above the threshold", ""),
    ("exits_above_threshold", "above the threshold at t_u only (no violation)", ""),
    ("late_reentries", "late re-entries", ""),
    ("min_dwell_shortfalls", "exits before the planned minimum dwell", ""),
    ("violations", "violations (all kinds)", ""),
    ("ticks", "control ticks", ""),
    ("simulated_s", "simulated time", "s"),
    ("crossing_overflow", "crossing list overflowed", ""),
]


def metrics_table(run: Run) -> TableData:
    m = run.metrics
    q = run.bounded_quantity
    bq_unit = {"V": "m² (V_σ)", "e": "m (‖e‖)"}.get(q or "", "")
    rows: List[List[str]] = []
    seen = set()
    for key, label, unit in METRICS:
        if key not in m:
            continue
        seen.add(key)
        value = m[key]
        if key == "planned_outside_inside_ratio" and not m.get("mean_min_dwell_s"):
            rows.append([label, "— (no minimum dwell)", ""])
            continue
        if unit == "%" and isinstance(value, (int, float)) and not isinstance(value, bool):
            rows.append([label, f"{100.0 * value:.1f}", "%"])
        else:
            rows.append([label, fmt_number(value), bq_unit if unit == "bq" else unit])
    for key in sorted(k for k in m if k not in seen):  # metrics added later still show
        rows.append([key, fmt_number(m[key]), ""])
    return TableData("Summary metrics", ["metric", "value", "unit"], rows, [], numeric=(False, True, False))


def parameters_table(run: Run) -> TableData:
    s = run.summary
    rows: List[List[str]] = []

    def add(label: str, value: Any, unit: str = "") -> None:
        if value is not None and value != "":
            rows.append([label, value if isinstance(value, str) else fmt_number(value), unit])

    add("scenario", s.get("scenario"))
    add("description", s.get("description"))
    add("seed", s.get("seed"))
    add("design", s.get("design"))
    add("dwell-time condition", s.get("condition"))
    q = run.bounded_quantity
    add("bounded quantity", {"V": "V_σ (Lyapunov-like function)", "e": "‖e‖ (tracking error)"}.get(q or "", q))
    names = {"V": ("V_M", "V_T"), "e": ("e_M", "ê_T")}.get(q or "", ("upper bound", "threshold"))
    unit = {"V": "m²", "e": "m"}.get(q or "", "")
    add(f"upper bound {names[0]}", s.get("upper_bound"), unit)
    add(f"threshold {names[1]}", s.get("threshold") if run.threshold is not None else "none", unit if run.threshold else "")
    if s.get("reset_bound") is not None:
        # Chapter 5, no threshold: ẽ_r,I, for the relay the bound on ‖ẽ_r‖ when it reaches its target ((5-15)
        # with V_r̃,I), for the explorer the worst-case reset error an update without the relay's bound assumes.
        reset_name = (s.get("bound_names") or {}).get("reset") or "reset bound"
        what = "bound on ‖ẽ_r‖ at the target" if s.get("design") == "chapter5-relay" else "worst-case reset error"
        add(f"{what} ẽ_r,I ({reset_name})", s.get("reset_bound"), "m")
    if "bound_mapping" in s:
        add("bound mapping", s.get("bound_mapping"))
    add("disturbance bound d̄", s.get("d_bar"), "m/s")
    add("observer d̄", s.get("observer_d_bar"), "m/s")
    add("Lipschitz constant c", s.get("lipschitz"))
    add("feedback region", (run.region or {}).get("description"))
    add("desired path", (run.path or {}).get("description"))
    planner = run.planner
    if planner:
        add("partition weights p0..p3", planner.get("weights"))
        for key in sorted(k for k in planner if k != "weights"):
            add(f"planner {key.replace('_', ' ')}", planner[key], {"cushion_depth": "m"}.get(key, ""))
    add("state dimension", s.get("state_dim"))
    add("initial state x(0)", s.get("x0"))
    add("initial estimate x̂(0)", s.get("x_hat0"))
    add("control period", s.get("control_period_s"), "s")
    add("duration", s.get("duration_s"), "s")
    add("recorded every", s.get("record_every"), "ticks")
    return TableData("Run parameters", ["parameter", "value", "unit"], rows, [], numeric=(False, False, False))


def dwell_table(run: Run) -> Optional[TableData]:
    """Table 3-1 (planned vs actual dwell per cycle), one row per cycle of cycles.csv."""
    c = run.cycles
    if c is None:
        return None
    header = ["cycle", "inside from (s)", "min. dwell planned (s)", "inside actual (s)", "exit t_u (s)",
              "max. dwell planned (s)", "outside actual (s)", "budget used (%)", "on path (s)", "flags"]
    rows: List[List[str]] = []
    q = run.bounded_quantity
    value_name = {"V": "V_σ", "e": "‖ê‖"}.get(q or "", "value")
    has = {name: name in c for name in ("late", "threshold_violated", "bound_violated", "time_on_path_s", "value_at_exit", "peak_outside")}
    for i in range(len(c)):
        entry = c["entry_s"][i]
        ongoing = not (np.isfinite(entry) and entry >= 0)
        planned_max = c["planned_max_dwell_s"][i]
        outside = c["actual_outside_s"][i]
        used = "—" if ongoing or not planned_max > 0 else f"{100.0 * outside / planned_max:.1f}"
        flags = []
        if has["late"] and c["late"][i] > 0:
            flags.append("late")
        if has["threshold_violated"] and c["threshold_violated"][i] > 0:
            flags.append("threshold")
        if has["bound_violated"] and c["bound_violated"][i] > 0:
            flags.append("bound")
        if "min_dwell_shortfall" in c and c["min_dwell_shortfall"][i] > 0:  # counted by min_dwell_shortfalls
            flags.append("left before min. dwell")
        if ongoing:
            flags.append("ongoing at end")
        rows.append([
            str(int(c["cycle"][i])), _seconds(c["inside_start_s"][i]), _seconds(c["planned_min_dwell_s"][i]),
            _seconds(c["actual_inside_s"][i]), _seconds(c["exit_s"][i]), _seconds(planned_max),
            "—" if ongoing else _seconds(outside), used,
            _seconds(c["time_on_path_s"][i]) if has["time_on_path_s"] and not ongoing else "—",
            ", ".join(flags) or "ok",
        ])
    footer: List[List[str]] = []
    if len(c):
        done = c["entry_s"] >= 0

        def mean(values: np.ndarray) -> str:
            v = values[np.isfinite(values) & (values >= 0)]
            return "—" if v.size == 0 else f"{float(np.mean(v)):.3f}"

        footer.append(["mean", "", mean(c["planned_min_dwell_s"]), mean(c["actual_inside_s"][done]), "",
                       mean(c["planned_max_dwell_s"]), mean(c["actual_outside_s"][done]), "",
                       mean(c["time_on_path_s"][done]) if has["time_on_path_s"] else "—", ""])
    note = ("Planned dwell times are the budget the supervisor computed (minimum at entry, maximum at the start of the "
            "excursion); actual times run from the true state's entry into F to the supervisor's t_u (exit: the last "
            "measurement before it found feedback lost) and from t_u to the true state's re-entry. 'budget used' is time "
            "outside over "
            f"the planned maximum. Flags: late re-entry, {value_name} above the threshold where the budget started "
            "(the planner left, or the last measurement), bound exceeded outside, "
            "left F before the planned minimum dwell was served (the cycles counted by min_dwell_shortfalls). Means "
            "of actual times are over the completed cycles, as in the summary metrics.")
    return TableData("Dwell times per cycle (as Table 3-1)", header, rows, footer, note=note,
                     numeric=[True] * (len(header) - 1) + [False])


def partition_table(run: Run) -> Optional[TableData]:
    """Table 3-2: the planned maximum dwell time split by the partition weights p1..p3."""
    c = run.cycles
    weights = run.planner.get("weights")
    if c is None or not isinstance(weights, list) or len(c) == 0:
        return None
    try:
        w = [float(v) for v in weights]
    except (TypeError, ValueError):
        return None
    parts = [(j, p) for j, p in enumerate(w) if p > 0]
    if not parts:
        return None
    labels = {0: "u0, hold", 1: "u1, to the path", 2: "u2, on the path", 3: "u3, back to the cushion"}
    header = ["cycle", "max. dwell planned (s)"] + [f"part {j} ({100 * p:.0f} %, {labels.get(j, 'partition')}) (s)" for j, p in parts]
    rows = []
    for i in range(len(c)):
        total = c["planned_max_dwell_s"][i]
        rows.append([str(int(c["cycle"][i])), _seconds(total)] + [_seconds(p * total) for _, p in parts])
    note = "Partition j of the excursion lasts p_j Δt_u, with the weights of the planner (3-24), (4-20), (4-21)."
    return TableData("Maximum dwell time partitions (as Table 3-2)", header, rows, [], note=note,
                     numeric=[True] * len(header))
