"""One palette and one set of line styles for every figure of every run.

Mode colours follow the dissertation's figures: green while the agent has
state feedback (mode a), red while it has none (mode u); the feedback region
is grey, the desired path a dotted black line.
"""

from __future__ import annotations

from typing import Any, Dict

FEEDBACK = "#2ca02c"       # mode a: feedback available
DENIED = "#d62728"         # mode u: feedback denied
REGION_FACE = "#d4d4d4"
REGION_EDGE = "#8a8a8a"
DESIRED = "#000000"        # desired path x_d
REFERENCE = "#1f77b4"      # switching / auxiliary trajectory x_σ
ESTIMATE = "#9467bd"       # estimate x̂
BOUND = "#000000"          # upper bound (V_M, e_M)
THRESHOLD = "#555555"      # threshold (V_T, ê_T)
WORST_CASE = "#8c564b"     # the supervisor's propagated worst-case bound
CROSSING = "#3a3a3a"       # instants the true state crossed ∂F
SHADE_ALPHA = 0.10

# One colour per signal, the same in every figure.
SIGNALS: Dict[str, Dict[str, str]] = {
    "e":       {"color": "#0b3d91", "label": r"$\Vert e\Vert $",         "name": "tracking error  e = x − x_σ"},
    "e_hat":   {"color": "#ff7f0e", "label": r"$\Vert \hat{e}\Vert $",   "name": "estimate tracking error  ê = x̂ − x_σ"},
    "e_tilde": {"color": "#9467bd", "label": r"$\Vert \tilde{e}\Vert $", "name": "estimation error  ẽ = x − x̂"},
    "z":       {"color": "#17a2b8", "label": r"$\Vert z\Vert $",         "name": "composite error  z = [ê; ẽ]"},
    "V":       {"color": "#222222", "label": r"$V_\sigma$",      "name": "Lyapunov-like function  V_σ = ½‖z‖²"},
}

# Planner phases by name: summary.json's "phases" lists the name of each value of
# timeseries.csv's "phase" column (the supervisor's planning::SwitchingPhase).
PHASES: Dict[str, Dict[str, str]] = {
    "idle": {"name": "idle", "color": "#f0f0f0"},
    "inside": {"name": r"inside $\mathcal{F}$", "color": "#a1d99b"},
    "awaiting_exit": {"name": "awaiting exit", "color": "#fee391"},
    "u0": {"name": "u0: hold", "color": "#d9d9d9"},
    "u1": {"name": "u1: to the path", "color": "#9ecae1"},
    "u2": {"name": "u2: on the path", "color": "#3182bd"},
    "u3": {"name": "u3: to the cushion", "color": "#bcbddc"},
    "at_cushion": {"name": "at the cushion", "color": "#bf9b7a"},
}

LINE = {
    "bound": {"color": BOUND, "linestyle": (0, (6, 3)), "linewidth": 1.2},
    "threshold": {"color": THRESHOLD, "linestyle": (0, (3, 2)), "linewidth": 1.1},
    "worst_case": {"color": WORST_CASE, "linestyle": (0, (1, 1.5)), "linewidth": 1.2},
    "crossing": {"color": CROSSING, "linestyle": (0, (5, 2, 1, 2)), "linewidth": 0.6, "alpha": 0.6},
    "desired": {"color": DESIRED, "linestyle": (0, (1, 2)), "linewidth": 1.3},
    "reference": {"color": REFERENCE, "linestyle": "-", "linewidth": 1.0, "alpha": 0.9},
    "estimate": {"color": ESTIMATE, "linestyle": "-", "linewidth": 0.7, "alpha": 0.55},
    "agent": {"linewidth": 1.6},
}

# Paper-sized figures: about a column width wide, fonts readable when printed.
WIDTH_IN = 6.4
RC: Dict[str, Any] = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "axes.grid": True,
    "grid.color": "#e6e6e6",
    "grid.linewidth": 0.6,
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.framealpha": 0.9,
    "legend.edgecolor": "#cccccc",
    "savefig.dpi": 200,
    "figure.dpi": 200,             # = savefig.dpi: layout and PNG share text metrics
    "path.simplify": True,
    "svg.hashsalt": "dwell",       # reproducible SVG ids
    "svg.fonttype": "path",
}

MODE_NAMES = {0: "feedback (mode a)", 1: "no feedback (mode u)"}
MODE_COLORS = {0: FEEDBACK, 1: DENIED}
