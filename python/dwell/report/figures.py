"""The figures of a run, as a registry of builders keyed on what the run holds.

A builder says what it needs (timeseries columns, summary.json keys, a
predicate on the metadata) and draws from the run directory only, never from
the scenario's name. `figures_for(run)` lists the builders that apply; a
later chapter registers its own with `register_figure` (a landmark and camera
cone view for chapter 2, network weights and contact instants for chapter 5).

Figures (after the dissertation):
    trajectory  top-down view (Figures 3-1, 3-4, 4-1, 4-3)
    errors      ‖e‖, ‖ê‖, ‖ẽ‖, ‖z‖ with bounds and crossings (3-2, 3-5..3-8)
    bounded     the bounded quantity (V_σ or ‖e‖) with its bound, threshold and
                the supervisor's worst-case bound (3-9, 4-2, 4-4)
    budget      the dwell budget left and the planner phase over time
    dwell       planned vs actual dwell time per cycle (Tables 3-1, 3-2)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter, MaxNLocator

from . import style
from .decimate import DEFAULT_POINTS, change_indices, minmax_indices, runs_by_value, spans
from .layers import TRAJECTORY_LAYERS, LayerContext
from .rundir import Run

Builder = Callable[[Run], Figure]


@dataclass
class FigureSpec:
    name: str                      # file stem: figures/<name>.png, .svg
    title: str                     # heading in report.html
    caption: Callable[[Run], str]  # what the figure shows, for report.html
    build: Builder
    order: int
    columns: Tuple[str, ...] = ()          # timeseries.csv columns it needs
    any_columns: Tuple[str, ...] = ()      # ... at least one of these
    metadata: Tuple[str, ...] = ()         # summary.json keys it needs
    when: Optional[Callable[[Run], bool]] = None
    dissertation: str = ""                 # the figures it corresponds to
    # False: the figure is not this design's at all (not made, not listed as skipped).
    applies: Optional[Callable[[Run], bool]] = None

    def missing(self, run: Run) -> Optional[str]:
        """Why this figure does not apply to the run, or None if it does."""
        absent = [c for c in self.columns if c not in run.series]
        if absent:
            return f"timeseries.csv has no {', '.join(absent)}"
        if self.any_columns and not any(c in run.series for c in self.any_columns):
            return f"timeseries.csv has none of {', '.join(self.any_columns)}"
        absent = [k for k in self.metadata if k not in run.summary]
        if absent:
            return f"summary.json has no {', '.join(absent)}"
        if self.when is not None and not self.when(run):
            return "does not apply to this run"
        return None


FIGURES: List[FigureSpec] = []


def register_figure(name: str, title: str, order: int, caption: "str | Callable[[Run], str]" = "", **needs: Any):
    """Decorator: adds (or replaces) a figure builder in the registry."""
    def wrap(build: Builder) -> Builder:
        cap = caption if callable(caption) else (lambda run, text=caption: text)
        spec = FigureSpec(name=name, title=title, caption=cap, build=build, order=order, **needs)
        FIGURES[:] = [f for f in FIGURES if f.name != name]
        FIGURES.append(spec)
        FIGURES.sort(key=lambda f: f.order)
        return build
    return wrap


def figures_for(run: Run) -> List[Tuple[FigureSpec, Optional[str]]]:
    """Every registered figure with the reason it is skipped (None: it applies)."""
    return [(spec, spec.missing(run)) for spec in FIGURES if spec.applies is None or spec.applies(run)]


# --- shared pieces ---------------------------------------------------------------


def new_figure(height_in: float, width_in: float = style.WIDTH_IN) -> Figure:
    return Figure(figsize=(width_in, height_in), layout="constrained")


def stacked_axes(fig: Figure, n: int, legend_height: float = 0.0, height_ratios: Optional[Sequence[float]] = None):
    """n axes sharing t, stacked, plus (if legend_height > 0) an empty row below for the legend."""
    ratios = list(height_ratios or [1.0] * n)
    rows = n + (1 if legend_height > 0 else 0)
    if legend_height > 0:
        ratios.append(legend_height)
    grid = fig.add_gridspec(rows, 1, height_ratios=ratios)
    axes: List[Axes] = []
    for i in range(n):
        axes.append(fig.add_subplot(grid[i], sharex=axes[0] if axes else None))
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    legend_ax = None
    if legend_height > 0:
        legend_ax = fig.add_subplot(grid[n])
        legend_ax.axis("off")
    return axes, legend_ax


def legend_below(legend_ax: Optional[Axes], handles: List[Any], ncols: int) -> None:
    """The legend in its row below the axes, in at most `ncols` columns and in
    as few as it takes to fit the figure's width (long labels, such as chapter
    2's crossings, would otherwise be cut off at both edges)."""
    if legend_ax is None or not handles:
        return
    fig = legend_ax.figure
    renderer = FigureCanvasAgg(fig).get_renderer()  # text metrics at the figure's dpi
    width = fig.get_figwidth() * fig.dpi
    for columns in range(max(1, min(ncols, len(handles))), 0, -1):
        legend = legend_ax.legend(handles=handles, loc="center", ncols=columns, frameon=False)
        if columns == 1 or legend.get_window_extent(renderer).width <= 0.98 * width:
            break
        legend.remove()


def time_axis(run: Run) -> np.ndarray:
    return run.series["t"]


def shade_modes(ax: Axes, t: np.ndarray, mode: Optional[np.ndarray]) -> None:
    """Background tint per mode span (green: feedback, red: none), one artist for all spans."""
    if mode is None or len(t) == 0:
        return
    by_mode: Dict[int, List[Any]] = {}
    for start, end, m in spans(t, mode):
        by_mode.setdefault(int(m), []).append([(start, 0.0), (start, 1.0), (end, 1.0), (end, 0.0)])
    for m, boxes in by_mode.items():
        ax.add_collection(PolyCollection(boxes, facecolors=style.MODE_COLORS.get(m, "#999999"), edgecolors="none",
                                         alpha=style.SHADE_ALPHA, transform=ax.get_xaxis_transform(), zorder=0))


def mode_handles() -> List[Any]:
    return [Patch(facecolor=style.FEEDBACK, alpha=0.25, label="feedback (in $\\mathcal{F}$)"),
            Patch(facecolor=style.DENIED, alpha=0.25, label="no feedback")]


def draw_crossings(ax: Axes, run: Run) -> bool:
    times = np.concatenate(list(run.crossings().values()))
    if times.size == 0:
        return False
    ax.vlines(times, 0.0, 1.0, transform=ax.get_xaxis_transform(), zorder=1, **style.LINE["crossing"])
    return True


def crossing_handle(run: Run) -> Line2D:
    """The true state's crossings of ∂F: for chapter 2, the landmark entering or leaving the camera's view."""
    label = ("landmark enters / leaves the view" if run.design == "chapter2"
             else r"$x$ crosses $\partial\mathcal{F}$")
    return Line2D([], [], label=label, **style.LINE["crossing"])


def plot_signal(ax: Axes, t: np.ndarray, y: np.ndarray, max_points: int = DEFAULT_POINTS, **kwargs: Any):
    idx = minmax_indices(y, max_points)
    return ax.plot(t[idx], y[idx], **kwargs)


def finish_time_axis(ax: Axes, t: np.ndarray) -> None:
    if len(t):
        ax.set_xlim(float(t[0]), float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0)


def label_line(ax: Axes, y: float, text: str, color: str, above: bool = True) -> None:
    ax.annotate(text, xy=(1.0, y), xycoords=("axes fraction", "data"), xytext=(-3, 2 if above else -2),
                textcoords="offset points", ha="right", va="bottom" if above else "top", fontsize=8, color=color,
                bbox=dict(boxstyle="square,pad=0.1", facecolor="white", edgecolor="none", alpha=0.7))


_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079")


def power_of_ten(value: float, _pos: Any = None) -> str:
    """Log-axis tick label as plain text (10⁻⁴): no mathtext, which is slow to lay out."""
    if value <= 0:
        return ""
    exponent = math.log10(value)
    if abs(exponent - round(exponent)) < 1e-9:
        return "10" + str(int(round(exponent))).translate(_SUPERSCRIPT)
    return f"{value:.3g}"


def finite_max(values: np.ndarray) -> float:
    """Largest finite value, 0 when there is none (an all-NaN or empty column)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(v.max()) if v.size else 0.0


def fmt(value: float) -> str:
    return f"{value:.4g}"


# --- the bounds each signal inherits from the bounded quantity ---------------------


@dataclass
class Limit:
    value: float
    label: str  # e.g. "2√V_M = 0.9 m"
    kind: str   # "bound" or "threshold"


def implied_limits(run: Run, signal: str) -> List[Limit]:
    """The bound and threshold the theory puts on a signal, in its own units.

    Bounded quantity V (chapter 3, V_σ = ½‖z‖² (3-13)): ‖z‖, ‖ê‖, ‖ẽ‖ ≤ √(2V) and
    ‖e‖ = ‖ê + ẽ‖ ≤ √2‖z‖ = 2√V (§3.5). Bounded quantity e (chapter 4): e_M on
    ‖e‖; the threshold ê_T is on ‖ê‖ at exit, drawn on ‖e‖ too as in Figure 4-2.
    """
    out: List[Limit] = []
    q = run.bounded_quantity
    ub, th = run.upper_bound, run.threshold
    if q == "V":
        if signal == "e":
            f, sym = (lambda v: 2.0 * math.sqrt(v)), "2\\sqrt{{V_{}}}"
        elif signal in ("z", "e_hat", "e_tilde"):
            f, sym = (lambda v: math.sqrt(2.0 * v)), "\\sqrt{{2V_{}}}"
        else:
            return out
        if ub is not None and ub > 0:
            out.append(Limit(f(ub), f"${sym.format('M')}$ = {fmt(f(ub))} m", "bound"))
        if th is not None:
            out.append(Limit(f(th), f"${sym.format('T')}$ = {fmt(f(th))} m", "threshold"))
    elif q == "e":
        if signal == "e" and ub is not None:
            out.append(Limit(ub, f"$e_M$ = {fmt(ub)} m", "bound"))
        if th is not None and signal in ("e", run.threshold_quantity):
            out.append(Limit(th, f"$\\hat{{e}}_T$ = {fmt(th)} m", "threshold"))
    return out


def draw_limits(ax: Axes, limits: Sequence[Limit], peak: float, drawn: Optional[set] = None) -> float:
    """Draws the limits; returns the y top. A bound far above the signal stays off-scale, noted at the top.
    The kinds of the limits drawn as lines are added to `drawn`."""
    top = peak * 1.12 if peak > 0 else 1.0
    shown = [lim for lim in limits if lim.value <= 4.0 * max(peak, 1e-300)]
    top = max([top] + [lim.value * 1.1 for lim in shown])
    above = []
    for lim in limits:
        line = style.LINE[lim.kind]
        if lim.value <= top:
            if drawn is not None:
                drawn.add(lim.kind)
            ax.axhline(lim.value, zorder=2, **line)
            label_line(ax, lim.value, lim.label, line["color"])
        else:
            above.append(lim.label)
    if above:
        ax.annotate(", ".join(above) + " (above the plot) \u2191", xy=(1.0, 1.0), xycoords="axes fraction",
                    xytext=(-3, -3), textcoords="offset points", ha="right", va="top", fontsize=8, color=style.BOUND,
                    bbox=dict(boxstyle="square,pad=0.1", facecolor="white", edgecolor="none", alpha=0.7))
    return top


# --- trajectory ------------------------------------------------------------------------


def _trajectory_caption(run: Run) -> str:
    parts = ["Top-down view of the state components {} and {}.".format(*[f"x_{c}" for c in (run.plane() or [0, 1])])]
    region = (run.region or {}).get("description")
    path = (run.path or {}).get("description")
    if region:
        parts.append(f"Grey: the feedback region ({region}).")
    if path:
        parts.append(f"Dotted: the desired path ({path}).")
    reference = ("the switching trajectory" if run.design.startswith("chapter3")
                 else "the reference q_d (2-6)" if run.design == "chapter2" else "the auxiliary trajectory")
    if run.design == "chapter2":
        parts.append("Star: the landmark; grey cones: the camera's view at nine poses.")
    parts.append(f"Blue: {reference}; the agent's path is green while it has feedback and red while it has none "
                 "(mode as the supervisor knows it); circle: start, square: end.")
    return " ".join(parts)


@register_figure("trajectory", "Trajectory", order=10, caption=_trajectory_caption,
                 columns=("t",), when=lambda run: run.plane() is not None,
                 dissertation="Figures 3-1, 3-4, 4-1, 4-3")
def trajectory_figure(run: Run) -> Figure:
    plane = run.plane() or [0, 1]
    fig = new_figure(4.6)
    ax = fig.add_subplot()
    ctx = LayerContext(run=run, ax=ax, plane=plane, handles=[], extent=[])
    for _, _, layer in TRAJECTORY_LAYERS:
        layer(ctx)
    ax.set_aspect("equal", adjustable="datalim")
    if ctx.extent:
        pts = np.vstack(ctx.extent)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if len(pts):
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            pad = 0.06 * float(np.max(hi - lo)) if np.max(hi - lo) > 0 else 1.0
            ax.set_xlim(lo[0] - pad, hi[0] + pad)
            ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_xlabel(f"$x_{{{plane[0]}}}$ (m)")
    ax.set_ylabel(f"$x_{{{plane[1]}}}$ (m)")
    duration = float(run.series["t"][-1]) if len(run.series) else 0.0
    ax.set_title(f"{run.title}: trajectory over {duration:g} s")
    ax.legend(handles=ctx.handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    return fig


# --- error norms -------------------------------------------------------------------------

ERROR_SIGNALS = ("e", "e_hat", "e_tilde", "z")


@register_figure("errors", "Error norms", order=20, any_columns=ERROR_SIGNALS, columns=("t",),
                 caption=lambda run: (
                     "Norms of the tracking error e = x − x_σ, the estimate tracking error ê = x̂ − x_σ, the estimation "
                     "error ẽ = x − x̂ and the composite error z = [ê; ẽ] (true values). Dashed: the bound and threshold "
                     "the dwell-time design implies for each signal"
                     + (" (from V_M and V_T: ‖e‖ ≤ 2√V, ‖z‖, ‖ê‖, ‖ẽ‖ ≤ √(2V))" if run.bounded_quantity == "V" else "")
                     + ". Dash-dot: the instants the true state crossed the boundary of F; background: green with "
                       "feedback, red without. Plotted min/max-decimated; the data is complete in timeseries.csv."),
                 dissertation="Figures 3-2, 3-5 to 3-8, 4-2, 4-4")
def errors_figure(run: Run) -> Figure:
    signals = [s for s in ERROR_SIGNALS if s in run.series]
    t = time_axis(run)
    mode = run.series.get("mode")
    fig = new_figure(1.6 + 1.5 * len(signals))
    axes, legend_ax = stacked_axes(fig, len(signals), legend_height=0.22)
    have_crossings = False
    kinds = set()
    for ax, name in zip(axes, signals):
        y = run.series[name]
        spec = style.SIGNALS[name]
        shade_modes(ax, t, mode)
        have_crossings = draw_crossings(ax, run) or have_crossings
        plot_signal(ax, t, y, color=spec["color"], linewidth=1.0, zorder=3)
        limits = implied_limits(run, name)
        peak = finite_max(y)
        top = draw_limits(ax, limits, peak, kinds)
        ax.set_ylim(0.0, top)
        ax.set_ylabel(f"{spec['label']} (m)")
        finish_time_axis(ax, t)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(f"{run.title}: error norms")
    handles = mode_handles() if mode is not None else []
    if have_crossings:
        handles.append(crossing_handle(run))
    if "bound" in kinds:
        handles.append(Line2D([], [], label="upper bound", **style.LINE["bound"]))
    if "threshold" in kinds:
        handles.append(Line2D([], [], label="threshold", **style.LINE["threshold"]))
    legend_below(legend_ax, handles, ncols=5)
    return fig


# --- the bounded quantity ------------------------------------------------------------


def _bounded_caption(run: Run) -> str:
    if run.bounded_quantity == "V":
        what = "The Lyapunov-like function V_σ = ½‖z‖² with the bound V_M and the threshold V_T (dashed)"
    else:
        what = "The tracking error ‖e‖ with the bound e_M" + (" and the threshold ê_T on ‖ê‖ (dashed; ‖ê‖ thin)" if run.threshold else " (dashed; a reset map needs no threshold)")
    return (what + ". Dotted brown: the worst-case bound the supervisor propagates outside F from the start of each "
            "excursion (in F it is the value itself). Dash-dot: boundary crossings; background: mode.")


@register_figure("bounded", "Bounded quantity", order=30, caption=_bounded_caption, columns=("t",),
                 any_columns=("bounded", "V", "e"), metadata=("bounded_quantity",),
                 when=lambda run: run.bounded_quantity in ("V", "e"),
                 dissertation="Figures 3-9, 4-2, 4-4")
def bounded_figure(run: Run) -> Figure:
    q = run.bounded_quantity
    t = time_axis(run)
    series = run.series
    signal = "V" if q == "V" else "e"
    y = series.get("bounded")
    if y is None:
        y = series[signal]
    spec = style.SIGNALS[signal]
    ub, th = run.upper_bound, run.threshold
    # Log scale when a linear one would flatten the signal or the threshold against zero.
    peak_y = finite_max(y)
    log = ub is not None and ub > 0 and ((th is not None and ub / th >= 20.0) or 0.0 < peak_y < 0.1 * ub)
    fig = new_figure(4.0)
    (ax,), legend_ax = stacked_axes(fig, 1, legend_height=0.3)
    shade_modes(ax, t, series.get("mode"))
    context = mode_handles() if "mode" in series else []
    if draw_crossings(ax, run):
        context.append(crossing_handle(run))
    handles: List[Any] = []
    floor = None
    if log:
        positive = y[y > 0]
        reference = th if th is not None else ub * 1e-3
        floor = max(min(float(np.min(positive)) if positive.size else reference, reference) * 0.3, reference * 1e-4)
    def shown(values: np.ndarray) -> np.ndarray:
        return np.maximum(values, floor) if floor is not None else values
    line = plot_signal(ax, t, shown(y), color=spec["color"], linewidth=1.1, zorder=4, label=spec["label"])[0]
    handles.insert(0, line)
    tq = run.threshold_quantity
    if q == "e" and th is not None and tq and tq != signal and tq in series:
        other = style.SIGNALS.get(tq, {"color": "#777777", "label": tq})
        handles.insert(1, plot_signal(ax, t, series[tq], color=other["color"], linewidth=0.7, alpha=0.8, zorder=3,
                                      label=other["label"])[0])
    if "bound" in series:
        handles.append(plot_signal(ax, t, shown(series["bound"]), zorder=3, label="worst-case bound (supervisor)",
                                   **style.LINE["worst_case"])[0])
    unit = " (m)" if q == "e" else r" (m$^2$)"
    names = ("V_M", "V_T") if q == "V" else ("e_M", "\\hat{e}_T")
    if ub is not None:
        ax.axhline(ub, zorder=2, **style.LINE["bound"])
        label_line(ax, ub, f"${names[0]}$ = {fmt(ub)}", style.BOUND)
        handles.append(Line2D([], [], label=f"${names[0]}$ (upper bound)", **style.LINE["bound"]))
    if th is not None:
        ax.axhline(th, zorder=2, **style.LINE["threshold"])
        label_line(ax, th, f"${names[1]}$ = {fmt(th)}", style.THRESHOLD)
        handles.append(Line2D([], [], label=f"${names[1]}$ (threshold)", **style.LINE["threshold"]))
    if log:
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(FuncFormatter(power_of_ten))
        ax.set_ylim(floor, max(peak_y, ub or 0.0) * 2.0)
    else:
        peak = max([peak_y] + ([finite_max(series["bound"])] if "bound" in series else []) + [ub or 0.0])
        ax.set_ylim(0.0, peak * 1.1 if peak > 0 else 1.0)
    ax.set_ylabel(spec["label"] + unit + (" (log scale)" if log else ""))
    ax.set_xlabel("t (s)")
    finish_time_axis(ax, t)
    ax.set_title(f"{run.title}: " + ("$V_\\sigma$ with $V_M$ and $V_T$" if q == "V" else "$\\Vert e\\Vert $ with $e_M$" + (" and $\\hat{e}_T$" if th else "")))
    legend_below(legend_ax, handles + context, ncols=3)
    return fig


# --- dwell budget over time -------------------------------------------------------------


def _phase_table(run: Run) -> Dict[int, Dict[str, str]]:
    """Label and colour of each value of the "phase" column, from summary.json's "phases"."""
    listed = run.summary.get("phases")
    names = listed if isinstance(listed, list) else []
    return {k: dict(style.PHASES.get(str(name), {"name": str(name), "color": "#cccccc"})) for k, name in enumerate(names)}


@register_figure("budget", "Dwell budget", order=40, columns=("t", "budget_left"),
                 caption=("The dwell budget left as the supervisor counts it: during an excursion the maximum dwell "
                          "time still allowed (red; the excursion may end inside F, below zero means late), otherwise "
                          "the minimum dwell time still to serve in F (green). Background: mode. Lower panel: the "
                          "planner's phase (inside F, awaiting exit, the partitions u1 to the path, u2 on it, u3 back "
                          "to the cushion)."),
                 dissertation="")
def budget_figure(run: Run) -> Figure:
    t = time_axis(run)
    series = run.series
    budget = series["budget_left"]
    mode = series.get("mode")
    phase = series.get("phase")
    fig = new_figure(4.6 if phase is not None else 3.4)
    if phase is not None:
        (ax, lane), legend_ax = stacked_axes(fig, 2, legend_height=0.9, height_ratios=[4.2, 0.55])
    else:
        (ax,), legend_ax = stacked_axes(fig, 1, legend_height=0.3)
        lane = None
    shade_modes(ax, t, mode)
    handles: List[Any] = []
    idx = minmax_indices(budget, DEFAULT_POINTS)
    # What the budget counts, as the supervisor says it: the "budget_kind" column,
    # each value named by summary.json's "budget_kinds" (Status::budget_kind).
    counting = series.get("budget_kind")
    kinds = run.summary.get("budget_kinds")
    if counting is not None and isinstance(kinds, list):
        looks = {"min_dwell_left": (style.FEEDBACK, "minimum dwell left"),
                 "max_dwell_left": (style.DENIED, "maximum dwell left (excursion)")}
        look = {k: looks.get(str(name), ("#777777", str(name))) for k, name in enumerate(kinds)}
        changes = change_indices(counting)
        keep = np.unique(np.concatenate((idx, changes, np.maximum(changes - 1, 0))))
        pts = np.column_stack((t[keep], budget[keep]))
        pieces = runs_by_value(pts, counting[keep])
        ax.add_collection(LineCollection([p for p, _ in pieces],
                                         colors=[look.get(int(k), ("#777777", ""))[0] for _, k in pieces],
                                         linewidths=1.2, zorder=3))
        for k in sorted({int(v) for _, v in pieces}):
            color, label = look.get(k, ("#777777", f"budget kind {k}"))
            handles.append(Line2D([], [], color=color, linewidth=1.2, label=label))
    else:
        handles += ax.plot(t[idx], budget[idx], color="#333333", linewidth=1.2, label="budget left")
    if draw_crossings(ax, run):
        handles.append(crossing_handle(run))
    ax.axhline(0.0, color="#000000", linewidth=0.8, zorder=2)
    lo, hi = -finite_max(-budget), finite_max(budget)
    ax.set_ylim(min(0.0, lo) - 0.04 * max(hi - min(0.0, lo), 1e-9), hi * 1.08 if hi > 0 else 1.0)
    ax.set_ylabel("dwell budget left (s)")
    ax.set_title(f"{run.title}: dwell budget")
    finish_time_axis(ax, t)
    bottom = ax
    if lane is not None:
        table = _phase_table(run)
        boxes: Dict[int, List[Any]] = {}
        for start, end, p in spans(t, phase):
            boxes.setdefault(int(p), []).append([(start, 0.0), (start, 1.0), (end, 1.0), (end, 0.0)])
        for p, rects in sorted(boxes.items()):
            entry = table.get(p, {"name": f"phase {p}", "color": "#cccccc"})
            lane.add_collection(PolyCollection(rects, facecolors=entry["color"], edgecolors="none"))
        lane.set_ylim(0, 1)
        lane.set_yticks([])
        lane.grid(False)
        lane.set_ylabel("planner\nphase", rotation=0, ha="right", va="center", fontsize=8.5)
        finish_time_axis(lane, t)
        handles += [Patch(facecolor=table.get(p, {"color": "#ccc"})["color"], edgecolor="#999999",
                          label=table.get(p, {"name": f"phase {p}"})["name"]) for p in sorted(boxes)]
        bottom = lane
    bottom.set_xlabel("t (s)")
    legend_below(legend_ax, handles, ncols=3)
    return fig


# --- dwell times per cycle ----------------------------------------------------------------


@register_figure("dwell", "Dwell times per cycle", order=50, columns=("t",),
                 when=lambda run: run.cycles is not None and len(run.cycles) > 0,
                 caption=("Per cycle: the planned minimum dwell time against the time actually spent inside F (top), and "
                          "the planned maximum dwell time against the time actually spent outside (bottom). Hatched: "
                          "the excursion was still under way when the run ended."),
                 dissertation="Tables 3-1, 3-2")
def dwell_figure(run: Run) -> Figure:
    c = run.cycles
    assert c is not None
    k = c["cycle"]
    fig = new_figure(4.6)
    (top, bottom), legend_ax = stacked_axes(fig, 2, legend_height=0.3)
    planned_in, actual_in = c["planned_min_dwell_s"], c["actual_inside_s"]
    planned_out, actual_out = c["planned_max_dwell_s"], c["actual_outside_s"]
    ongoing = c["entry_s"] < 0
    done = ~ongoing
    t_end = float(run.series["t"][-1])
    so_far = np.where(c["exit_s"][ongoing] >= 0, t_end - c["exit_s"][ongoing], 0.0)
    if len(k) <= 40:  # bars, as readable as a table
        w = 0.38
        top.bar(k - w / 2, planned_in, w, color="white", edgecolor=style.FEEDBACK, linewidth=1.2, label="planned minimum dwell")
        top.bar(k + w / 2, actual_in, w, color=style.FEEDBACK, alpha=0.8, label="actual time inside")
        bottom.bar(k - w / 2, planned_out, w, color="white", edgecolor=style.DENIED, linewidth=1.2, label="planned maximum dwell")
        bottom.bar(k[done] + w / 2, actual_out[done], w, color=style.DENIED, alpha=0.8, label="actual time outside")
        if np.any(ongoing):
            bottom.bar(k[ongoing] + w / 2, so_far, w, color="white", edgecolor=style.DENIED, hatch="////", linewidth=0.8,
                       label="outside at the end of the run")
        offset = w / 2
    else:  # too many cycles for bars: planned as a line, actual as dots
        top.plot(k, planned_in, color=style.FEEDBACK, linewidth=1.0, drawstyle="steps-mid", label="planned minimum dwell")
        top.plot(k, actual_in, linestyle="none", marker="o", markersize=2.5, color=style.FEEDBACK, alpha=0.7,
                 label="actual time inside")
        bottom.plot(k, planned_out, color=style.DENIED, linewidth=1.0, drawstyle="steps-mid", label="planned maximum dwell")
        bottom.plot(k[done], actual_out[done], linestyle="none", marker="o", markersize=2.5, color=style.DENIED, alpha=0.7,
                    label="actual time outside")
        if np.any(ongoing):
            bottom.plot(k[ongoing], so_far, linestyle="none", marker="o", markersize=4, markerfacecolor="white",
                        color=style.DENIED, label="outside at the end of the run")
        offset = 0.0
    if "late" in c and np.any(c["late"] > 0):
        late = c["late"] > 0
        bottom.plot(k[late] + offset, actual_out[late], linestyle="none", marker="v", color="black", label="late re-entry")
    top.set_ylabel("inside $\\mathcal{F}$ (s)")
    bottom.set_ylabel("outside $\\mathcal{F}$ (s)")
    bottom.set_xlabel("cycle")
    for ax in (top, bottom):
        ax.set_ylim(0, ax.get_ylim()[1] * 1.05)
        ax.grid(axis="x", visible=False)
    handles = top.get_legend_handles_labels()[0] + bottom.get_legend_handles_labels()[0]
    legend_below(legend_ax, handles, ncols=3)
    bottom.xaxis.set_major_locator(MaxNLocator(nbins=20, integer=True))
    if len(planned_in) and np.all(planned_in == 0):
        top.annotate("planned minimum dwell: 0 s in every cycle", xy=(1.0, 1.0), xycoords="axes fraction",
                     xytext=(-3, -3), textcoords="offset points", ha="right", va="top", fontsize=8, color=style.FEEDBACK)
    top.set_title(f"{run.title}: planned and actual dwell times")
    return fig


# --- the chapter 5 relay's learning ---------------------------------------------------


LEARNING_COLUMNS = ("W_hat_norm", "weight_error_bound", "lambda_min", "budget_to_target_s", "budget_in_F_s")


def _learning_number(run: Run, section: str, key: str) -> Optional[float]:
    value = run.summary.get(section, {}).get(key)
    return float(value) if isinstance(value, (int, float)) else None


@register_figure("learning", "The relay's learning", order=45, columns=("t",) + LEARNING_COLUMNS,
                 caption=("The relay learning its drift (5-29): the norm of the network's weights ‖Ŵ‖_F against the "
                          "projection's bound W̄, and the bound on the weight error ‖W̃‖ the budgets use (W̄ until the "
                          "history stack is rich enough, λ_min ≥ λ̲, then the decaying bound of (5-43)/(5-45)) (top); "
                          "λ_min of the stack Σ Y_l Y_lᵀ against λ̲ (middle); the two budgets of Theorem 5.1 an exit "
                          "would get, to the target and until back in F (5-15) with (5-46), growing as the network "
                          "learns (bottom). Background: mode; vertical marks: the crossings of ∂F."),
                 dissertation="Figures 5-5, 5-6, 5-7",
                 applies=lambda run: "W_hat_norm" in (run.summary.get("design_values") or []))
def learning_figure(run: Run) -> Figure:
    t = time_axis(run)
    mode = run.series.get("mode")
    fig = new_figure(6.4)
    (weights, stack, budgets), legend_ax = stacked_axes(fig, 3, legend_height=0.3)
    handles: List[Any] = []
    have_crossings = False
    for ax in (weights, stack, budgets):
        shade_modes(ax, t, mode)
        have_crossings = draw_crossings(ax, run) or have_crossings
    w_hat = plot_signal(weights, t, run.series["W_hat_norm"], color=style.ESTIMATE, linewidth=1.1, zorder=3,
                        label=r"$\Vert \hat{W}\Vert_F$")[0]
    w_tilde = plot_signal(weights, t, run.series["weight_error_bound"], color=style.WORST_CASE, linewidth=1.1,
                          zorder=3, label=r"bound on $\Vert \tilde{W}\Vert_F$")[0]
    handles += [w_hat, w_tilde]
    w_bar = _learning_number(run, "learning", "weight_bound")
    w_true = _learning_number(run, "plant", "weight_norm")  # the simulator's true ‖W‖_F, for comparison
    levels = [finite_max(run.series["W_hat_norm"]), finite_max(run.series["weight_error_bound"])]
    if w_bar is not None:
        weights.axhline(w_bar, **style.LINE["bound"])
        handles.append(Line2D([], [], label=r"$\bar{W}$", **style.LINE["bound"]))
        levels.append(w_bar)
    if w_true is not None and w_true > 0:
        weights.axhline(w_true, **style.LINE["desired"])
        handles.append(Line2D([], [], label=r"true $\Vert W\Vert_F$", **style.LINE["desired"]))
        levels.append(w_true)
    # The weights and their error bound span decades: a log axis, from the smallest positive value.
    values = np.concatenate([run.series["W_hat_norm"], run.series["weight_error_bound"], np.array(levels)])
    positive = values[np.isfinite(values) & (values > 0)]
    if len(positive) and positive.max() > 50 * positive.min():
        weights.set_yscale("log")
        weights.set_ylim(0.5 * positive.min(), 2.0 * positive.max())
        weights.yaxis.set_major_formatter(FuncFormatter(power_of_ten))
    else:
        top = max(levels)
        weights.set_ylim(0.0, 1.08 * top if top > 0 else 1.0)
    weights.set_ylabel("weights")
    lam = plot_signal(stack, t, run.series["lambda_min"], color=style.REFERENCE, linewidth=1.1, zorder=3,
                      label=r"$\lambda_{\min}(\Sigma Y_l Y_l^\top)$")[0]
    handles.append(lam)
    lam_bar = _learning_number(run, "learning", "excitation_threshold")
    lam_top = finite_max(run.series["lambda_min"])
    if lam_bar is not None:
        stack.axhline(lam_bar, **style.LINE["threshold"])
        handles.append(Line2D([], [], label="excitation threshold λ̲", **style.LINE["threshold"]))
        lam_top = max(lam_top, lam_bar)
    stack.set_ylim(0.0, 1.08 * lam_top if lam_top > 0 else 1.0)
    stack.set_ylabel("stack")
    to_target = plot_signal(budgets, t, run.series["budget_to_target_s"], color=style.DENIED, linewidth=1.1,
                            zorder=3, label="budget to the target")[0]
    in_f = plot_signal(budgets, t, run.series["budget_in_F_s"], color=style.FEEDBACK, linewidth=1.1, zorder=3,
                       label=r"budget until back in $\mathcal{F}$")[0]
    handles += [to_target, in_f]
    b_top = max(finite_max(run.series["budget_to_target_s"]), finite_max(run.series["budget_in_F_s"]))
    budgets.set_ylim(0.0, 1.08 * b_top if b_top > 0 else 1.0)
    budgets.set_ylabel("budget (s)")
    for ax in (weights, stack, budgets):
        finish_time_axis(ax, t)
    budgets.set_xlabel("t (s)")
    weights.set_title(f"{run.title}: learning and budgets")
    if mode is not None:
        handles += mode_handles()
    if have_crossings:
        handles.append(crossing_handle(run))
    legend_below(legend_ax, handles, ncols=4)
    return fig

