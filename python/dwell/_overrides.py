"""Overrides as the C++ scenario loader takes them: Python values written as
YAML flow text (:func:`yaml_value`) and mappings, strings or pairs turned
into ``"key=value"`` strings (:func:`override_strings`).

Pure Python (numpy only, no ``_dwell``): the lowest module of the package's
API, imported by dwell._api and dwell._sweep, importing neither.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

__all__ = ["override_strings", "yaml_value"]


def yaml_value(value: Any) -> str:
    """A Python value as YAML flow text, as one would type it after ``--set key=``.

    str is passed through unchanged (it is YAML already: ``"sliding_mode"``,
    ``"[0, 0.3, 0.4, 0.3]"``); bool -> true/false; None -> null; numbers in
    their shortest round-trip form (integral floats without ``.0``, as the
    CLI's ``--duration 5``); sequences and numpy arrays -> ``[a, b, ...]``;
    mappings -> ``{k: v, ...}``.
    """
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        text = repr(v)
        return text[:-2] if text.endswith(".0") else text
    if isinstance(value, np.ndarray):
        return yaml_value(value.tolist())
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {yaml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, Iterable):
        return "[" + ", ".join(yaml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a scenario value")


def _flatten(prefix: str, value: Any, out: list[str]) -> None:
    if isinstance(value, Mapping):
        if not value:
            raise ValueError(f"override {prefix!r}: empty mapping")
        for k, v in value.items():
            if not isinstance(k, str):
                raise TypeError(f"override keys must be str, got {type(k).__name__} {k!r}")
            _flatten(f"{prefix}.{k}" if prefix else k, v, out)
    else:
        out.append(f"{prefix}={yaml_value(value)}")


def override_strings(overrides: Any = None, *, seed: int | None = None,
                     duration_s: float | None = None) -> list[str]:
    """Overrides as the C++ loader takes them: ``["key=value", ...]``.

    ``overrides`` is a mapping (dotted keys, or nested mappings flattened to
    dotted keys: ``{"dwell": {"V_T": 2e-4}}`` is ``dwell.V_T=0.0002``), a
    single ``"key=value"`` string, or an iterable of such strings or of
    ``(key, value)`` pairs. ``seed`` and ``duration_s`` are the CLI's
    ``--seed`` and ``--duration`` and come last.
    """
    out: list[str] = []
    if overrides is None:
        pass
    elif isinstance(overrides, Mapping):
        _flatten("", overrides, out)
    elif isinstance(overrides, str):
        out.append(overrides)
    elif isinstance(overrides, Iterable):
        for item in overrides:
            if isinstance(item, str):
                out.append(item)
            elif isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], str):
                _flatten(item[0], item[1], out)
            else:
                raise TypeError(f"override {item!r}: expected 'key=value' or a (key, value) pair")
    else:
        raise TypeError(f"overrides: expected a mapping or 'key=value' strings, got {type(overrides).__name__}")
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
            raise TypeError(f"seed must be an int, got {type(seed).__name__} {seed!r}")
        out.append(f"seed={int(seed)}")
    if duration_s is not None:
        out.append(f"duration_s={yaml_value(float(duration_s))}")
    return out
