"""Decimation for plotting only: the run's data is never dropped or altered.

A 30 s run at 1 kHz has 30 001 rows; a figure needs a few thousand points per
line. `minmax` keeps, per bucket of consecutive samples, the smallest and the
largest value, so peaks (the quantity a bound is about) and jumps survive;
`path_indices` thins a trajectory by stride but keeps every sample where the
mode changes, so colour changes land where they happened.
"""

from __future__ import annotations

from typing import List, Optional, Tuple

import numpy as np

DEFAULT_POINTS = 4000


def minmax_indices(y: np.ndarray, max_points: int = DEFAULT_POINTS) -> np.ndarray:
    """Sorted indices into y: first, last, and each bucket's argmin and argmax.

    At most max_points + 2 indices; all of them when y is short enough. NaN
    never wins a bucket unless the whole bucket is NaN.
    """
    y = np.asarray(y, dtype=float)
    n = y.shape[0]
    if n <= max(max_points, 2):
        return np.arange(n)
    buckets = max(1, max_points // 2)
    size = -(-n // buckets)  # ceil
    buckets = -(-n // size)
    padded = np.full(buckets * size, np.nan)
    padded[:n] = y
    rows = padded.reshape(buckets, size)
    lo = np.where(np.isnan(rows), np.inf, rows).argmin(axis=1)
    hi = np.where(np.isnan(rows), -np.inf, rows).argmax(axis=1)
    offsets = np.arange(buckets) * size
    idx = np.concatenate(([0, n - 1], lo + offsets, hi + offsets))
    idx = idx[idx < n]
    return np.unique(idx)


def minmax(t: np.ndarray, y: np.ndarray, max_points: int = DEFAULT_POINTS) -> Tuple[np.ndarray, np.ndarray]:
    idx = minmax_indices(y, max_points)
    return np.asarray(t)[idx], np.asarray(y)[idx]


def change_indices(values: np.ndarray) -> np.ndarray:
    """Indices i where values[i] != values[i-1] (i >= 1)."""
    v = np.asarray(values)
    if v.shape[0] < 2:
        return np.empty(0, dtype=int)
    return np.flatnonzero(v[1:] != v[:-1]) + 1


def path_indices(n: int, max_points: int = DEFAULT_POINTS, keep: Optional[np.ndarray] = None) -> np.ndarray:
    """Every k-th index (k so that about max_points remain), plus 0, n-1 and `keep` (and each keep-1)."""
    if n <= 0:
        return np.empty(0, dtype=int)
    step = max(1, -(-n // max(max_points, 2)))
    parts = [np.arange(0, n, step), np.array([n - 1])]
    if keep is not None and len(keep):
        keep = np.asarray(keep, dtype=int)
        parts += [keep, keep - 1]
    idx = np.unique(np.concatenate(parts))
    return idx[(idx >= 0) & (idx < n)]


def spans(t: np.ndarray, values: np.ndarray) -> List[Tuple[float, float, float]]:
    """Maximal runs of equal value as (start, end, value); each run ends where the next begins."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(values)
    if t.shape[0] == 0:
        return []
    cuts = change_indices(v)
    starts = np.concatenate(([0], cuts))
    ends = np.concatenate((cuts, [t.shape[0] - 1]))
    return [(float(t[s]), float(t[e]), float(v[s])) for s, e in zip(starts, ends)]


def runs_by_value(points: np.ndarray, values: np.ndarray) -> List[Tuple[np.ndarray, float]]:
    """Splits a polyline into runs of constant value; each run also holds the next run's first
    point, so the pieces join without gaps. Returns [(points_of_run, value), ...]."""
    points = np.asarray(points)
    values = np.asarray(values)
    n = points.shape[0]
    if n == 0:
        return []
    cuts = change_indices(values)
    starts = np.concatenate(([0], cuts))
    ends = np.concatenate((cuts, [n - 1]))
    return [(points[s:e + 1], float(values[s])) for s, e in zip(starts, ends)]
