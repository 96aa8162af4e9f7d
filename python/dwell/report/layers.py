"""Layers of the top-down view, keyed on what summary.json describes.

Each geometry type has a drawer: a region is drawn from
summary["region"]["geometry"] by REGION_SHAPES[type], a path from
summary["path"]["geometry"] by PATH_SHAPES[type]. A later chapter adds its
own (a camera cone, a landmark, a communication range) with
`register_region_shape` / `register_path_shape`, or a whole layer (another
agent, contact instants) with `register_trajectory_layer`. Unknown types are
skipped with a note in the report, never an error.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from . import style
from .decimate import DEFAULT_POINTS, change_indices, path_indices, runs_by_value
from .rundir import Agent, Run


@dataclass
class LayerContext:
    """What a layer draws into: the axes, the two plotted state components, the legend so far."""

    run: Run
    ax: Axes
    plane: Sequence[int]
    handles: List[Any]
    extent: List[np.ndarray]  # (k, 2) point sets the view must include

    def note(self, text: str) -> None:
        if text not in self.run.notes:
            self.run.notes.append(text)

    def add_handle(self, handle: Any) -> None:
        if handle.get_label() not in [h.get_label() for h in self.handles]:
            self.handles.append(handle)


RegionDrawer = Callable[[LayerContext, Dict[str, Any]], bool]
PathDrawer = Callable[[LayerContext, Dict[str, Any]], bool]
Layer = Callable[[LayerContext], None]

REGION_SHAPES: Dict[str, RegionDrawer] = {}
PATH_SHAPES: Dict[str, PathDrawer] = {}
TRAJECTORY_LAYERS: List[tuple] = []  # (order, name, layer)


def register_region_shape(kind: str):
    def wrap(fn: RegionDrawer) -> RegionDrawer:
        REGION_SHAPES[kind] = fn
        return fn
    return wrap


def register_path_shape(kind: str):
    def wrap(fn: PathDrawer) -> PathDrawer:
        PATH_SHAPES[kind] = fn
        return fn
    return wrap


def register_trajectory_layer(name: str, order: int):
    def wrap(fn: Layer) -> Layer:
        TRAJECTORY_LAYERS[:] = [entry for entry in TRAJECTORY_LAYERS if entry[1] != name]
        TRAJECTORY_LAYERS.append((order, name, fn))
        TRAJECTORY_LAYERS.sort(key=lambda entry: entry[0])
        return fn
    return wrap


def _in_plane(ctx: LayerContext, components: Optional[Sequence[int]]) -> Optional[List[int]]:
    """Positions of the plotted components within `components`, or None if the shape is elsewhere."""
    comps = list(components) if components is not None else [0, 1]
    try:
        return [comps.index(ctx.plane[0]), comps.index(ctx.plane[1])]
    except ValueError:
        return None


def add_region_patch(ctx: LayerContext, make: Callable[..., Any]) -> None:
    """Adds a region shape as an outline under a borderless face: where members of a union
    overlap, each face hides the others' outlines, so only the union's boundary shows."""
    ctx.ax.add_patch(make(facecolor="none", edgecolor=style.REGION_EDGE, linewidth=1.8, zorder=0.1))
    ctx.ax.add_patch(make(facecolor=style.REGION_FACE, edgecolor="none", linewidth=0.0, zorder=0.2))


@register_region_shape("disc")
def draw_disc(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    where = _in_plane(ctx, g.get("components"))
    if where is None:
        return False
    center = np.asarray(g.get("center", [0.0] * (max(where) + 1)), dtype=float)
    c = (center[where[0]], center[where[1]])
    r = float(g["radius"])
    add_region_patch(ctx, lambda **kw: Circle(c, r, **kw))
    ctx.extent.append(np.array([[c[0] - r, c[1] - r], [c[0] + r, c[1] + r]]))
    return True


@register_region_shape("polygon")
def draw_polygon(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    where = _in_plane(ctx, g.get("components"))
    if where is None:
        return False
    v = np.asarray(g["vertices"], dtype=float)[:, where]
    add_region_patch(ctx, lambda **kw: Polygon(v, closed=True, **kw))
    ctx.extent.append(v)
    return True


@register_region_shape("union")
def draw_union(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    drawn = False
    for member in g.get("members") or []:
        drawn = draw_region_geometry(ctx, member) or drawn
    return drawn


def draw_region_geometry(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    kind = str((g or {}).get("type"))
    drawer = REGION_SHAPES.get(kind)
    if drawer is None:
        ctx.note(f"feedback region of type '{kind}' is not drawn in the top-down view (no drawer for it yet)")
        return False
    try:
        return drawer(ctx, g)
    except (KeyError, TypeError, ValueError, IndexError) as e:
        ctx.note(f"feedback region of type '{kind}' could not be drawn: {e!r}")
        return False


@register_path_shape("circle")
def draw_circle_path(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    where = _in_plane(ctx, g.get("components"))
    if where is None:
        return False
    cx, cy = (float(v) for v in g.get("center", [0.0, 0.0]))
    r = float(g["radius"])
    a = np.linspace(0.0, 2.0 * np.pi, 721)
    pts = np.column_stack((cx + r * np.cos(a), cy + r * np.sin(a)))[:, where]
    ctx.ax.plot(pts[:, 0], pts[:, 1], zorder=2, **style.LINE["desired"])
    ctx.extent.append(pts)
    return True


@register_path_shape("polyline")
def draw_polyline_path(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    where = _in_plane(ctx, g.get("components"))
    if where is None:
        return False
    pts = np.asarray(g["waypoints"], dtype=float)[:, where]
    if g.get("closed"):
        pts = np.vstack((pts, pts[:1]))
    ctx.ax.plot(pts[:, 0], pts[:, 1], zorder=2, **style.LINE["desired"])
    ctx.ax.plot(pts[:, 0], pts[:, 1], linestyle="none", marker="o", markersize=2.5, color=style.DESIRED, zorder=2)
    ctx.extent.append(pts)
    return True


@register_region_shape("field_of_view")
def draw_field_of_view(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    """Chapter 2 (Figs 2-2, 2-5): the landmark l, and the camera's cone (±φ/2 about the camera axis
    θ + θ_cam) at a few poses of the agent; the region lives on the pose (x, y, θ), not in the plane."""
    if list(ctx.plane) != [0, 1]:
        return False
    lx, ly = float(g["landmark_x_m"]), float(g["landmark_y_m"])
    half = 0.5 * float(g["viewing_angle_rad"])
    offset = float(g.get("camera_offset_rad", 0.0))
    ctx.ax.plot(lx, ly, linestyle="none", marker="*", markersize=13, color=style.REGION_EDGE, zorder=6)
    ctx.add_handle(Line2D([], [], linestyle="none", marker="*", markersize=11, color=style.REGION_EDGE, label="landmark $l$"))
    ctx.extent.append(np.array([[lx, ly]]))
    block = ctx.run.series.block("x")
    if block is not None and block.shape[1] >= 3 and len(block):
        poses = block[np.linspace(0, len(block) - 1, 9).astype(int)]
        span = float(np.ptp(np.vstack((block[:, :2], [[lx, ly]])), axis=0).max()) or 1.0
        reach = float(g.get("max_range_m", 0.0)) or 0.15 * span
        for x, y, theta in poses[:, :3]:
            axis = theta + offset
            a = np.linspace(axis - half, axis + half, 25)
            cone = np.vstack(([x, y], np.column_stack((x + reach * np.cos(a), y + reach * np.sin(a))), [x, y]))
            ctx.ax.add_patch(Polygon(cone, closed=True, facecolor=style.REGION_FACE, edgecolor=style.REGION_EDGE,
                                     linewidth=0.6, alpha=0.7, zorder=0.3))
        ctx.add_handle(Patch(facecolor=style.REGION_FACE, edgecolor=style.REGION_EDGE, label="camera's view (sampled poses)"))
    return False  # not a region patch in the plane: the caller's legend entry would mislead


@register_path_shape("bezier")
def draw_bezier_path(ctx: LayerContext, g: Dict[str, Any]) -> bool:
    """Chapter 2's reference (2-6): cubic Bézier segments, with their control points."""
    if list(ctx.plane) != [0, 1]:
        return False
    s = np.linspace(0.0, 1.0, 101)[:, None]
    for seg in g["segments"]:
        p0, p1, p2, p3 = (np.asarray(p, dtype=float) for p in seg["control_points"])
        pts = (1 - s) ** 3 * p0 + 3 * (1 - s) ** 2 * s * p1 + 3 * (1 - s) * s ** 2 * p2 + s ** 3 * p3
        ctx.ax.plot(pts[:, 0], pts[:, 1], zorder=2, **style.LINE["desired"])
        ctx.extent.append(pts)
    return True


# --- the layers ----------------------------------------------------------------


@register_trajectory_layer("region", order=10)
def region_layer(ctx: LayerContext) -> None:
    region = ctx.run.region
    if not region or "geometry" not in region:
        ctx.note("summary.json describes no feedback region; none is drawn")
        return
    if draw_region_geometry(ctx, region["geometry"]):
        ctx.add_handle(Patch(facecolor=style.REGION_FACE, edgecolor=style.REGION_EDGE, label=r"feedback region $\mathcal{F}$"))


@register_trajectory_layer("desired_path", order=20)
def desired_path_layer(ctx: LayerContext) -> None:
    path = ctx.run.path
    if not path or "geometry" not in path:
        return
    kind = str(path["geometry"].get("type"))
    drawer = PATH_SHAPES.get(kind)
    if drawer is None:
        ctx.note(f"desired path of type '{kind}' is not drawn (no drawer for it yet)")
        return
    try:
        drawn = drawer(ctx, path["geometry"])
    except (KeyError, TypeError, ValueError, IndexError) as e:
        ctx.note(f"desired path of type '{kind}' could not be drawn: {e!r}")
        return
    if drawn:
        ctx.add_handle(Line2D([], [], label=r"desired path $x_d$", **style.LINE["desired"]))


def reference_label(run: Run) -> str:
    """Chapter 3 calls x_σ the switching trajectory x̄_d (3-24); chapter 4 the auxiliary trajectory (4-20);
    chapter 2's x_σ is the reference q_d of the path (2-6)."""
    if run.design.startswith("chapter3"):
        return r"switching trajectory $\bar{x}_d$"
    if run.design == "chapter2":  # no switching trajectory: the reference is the path itself (2-6)
        return r"reference $q_d$"
    return r"auxiliary trajectory $x_\sigma$"


def _plane_block(ctx: LayerContext, agent: Agent, name: str) -> Optional[np.ndarray]:
    block = ctx.run.series.block(agent.column(name))
    if block is None or block.shape[1] <= max(ctx.plane):
        return None
    return block[:, list(ctx.plane)]


@register_trajectory_layer("reference", order=30)
def reference_layer(ctx: LayerContext) -> None:
    for agent in ctx.run.agents:
        pts = _plane_block(ctx, agent, "x_sigma")
        if pts is None:
            continue
        idx = path_indices(len(pts), DEFAULT_POINTS)
        ctx.ax.plot(pts[idx, 0], pts[idx, 1], zorder=3, **style.LINE["reference"])
        ctx.extent.append(pts[idx])
        ctx.add_handle(Line2D([], [], label=reference_label(ctx.run), **style.LINE["reference"]))


@register_trajectory_layer("estimate", order=40)
def estimate_layer(ctx: LayerContext) -> None:
    for agent in ctx.run.agents:
        pts = _plane_block(ctx, agent, "x_hat")
        if pts is None:
            continue
        idx = path_indices(len(pts), DEFAULT_POINTS)
        ctx.ax.plot(pts[idx, 0], pts[idx, 1], zorder=4, **style.LINE["estimate"])
        ctx.add_handle(Line2D([], [], label=r"estimate $\hat{x}$", **style.LINE["estimate"]))


@register_trajectory_layer("agent", order=50)
def agent_layer(ctx: LayerContext) -> None:
    series = ctx.run.series
    for agent in ctx.run.agents:
        pts = _plane_block(ctx, agent, "x")
        if pts is None:
            ctx.note(f"timeseries.csv has no state columns {agent.column('x')}_* for the top-down view")
            continue
        mode = series.get(agent.column("mode"))
        if mode is None:
            mode = np.zeros(len(pts))
            ctx.note("timeseries.csv has no 'mode' column: the path is drawn in the feedback colour throughout")
        idx = path_indices(len(pts), DEFAULT_POINTS, keep=change_indices(mode))
        pieces = runs_by_value(pts[idx], mode[idx])
        lines = LineCollection([p for p, _ in pieces], colors=[style.MODE_COLORS.get(int(m), "#777777") for _, m in pieces],
                               linewidths=style.LINE["agent"]["linewidth"], zorder=5, capstyle="round", joinstyle="round")
        ctx.ax.add_collection(lines)
        ctx.extent.append(pts[idx])
        who = "" if len(ctx.run.agents) == 1 else f"{agent.label} "
        for m in sorted({int(v) for _, v in pieces}):
            ctx.add_handle(Line2D([], [], color=style.MODE_COLORS.get(m, "#777777"), linewidth=style.LINE["agent"]["linewidth"],
                                  label=f"{who}$x$, " + {0: "feedback", 1: "no feedback"}.get(m, f"mode {m}")))
        ctx.ax.plot(*pts[0], linestyle="none", marker="o", markersize=7, markerfacecolor="white",
                    markeredgecolor="black", markeredgewidth=1.3, zorder=7)
        ctx.ax.plot(*pts[-1], linestyle="none", marker="s", markersize=6.5, markerfacecolor="black",
                    markeredgecolor="white", markeredgewidth=0.8, zorder=7)
        ctx.add_handle(Line2D([], [], linestyle="none", marker="o", markersize=7, markerfacecolor="white",
                              markeredgecolor="black", markeredgewidth=1.3, label="start"))
        ctx.add_handle(Line2D([], [], linestyle="none", marker="s", markersize=6.5, markerfacecolor="black",
                              markeredgecolor="white", label="end"))
