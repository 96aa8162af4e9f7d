#!/usr/bin/env python3
"""Compares two run directories (or two trees of them) made by `dwell run`.

Usage: /usr/bin/python3 scripts/compare_runs.py OLD NEW

For every run directory under OLD (one holding summary.json), the one at the
same relative path under NEW must hold the same data: timeseries.csv and
cycles.csv cell for cell as text in every column OLD has (NEW may have more
columns), summary.json with every key of OLD at the same value (NEW may have
more keys), scenario.yaml byte for byte. Prints one line per difference and
exits 1 if there is any, 0 otherwise. Standard library only.
"""
import csv
import json
import sys
from pathlib import Path


def compare_csv(old: Path, new: Path) -> list:
    with old.open(newline="") as a, new.open(newline="") as b:
        ra, rb = list(csv.reader(a)), list(csv.reader(b))
    if not ra or not rb:
        return [f"{new}: empty"] if ra != rb else []
    missing = [c for c in ra[0] if c not in rb[0]]
    if missing:
        return [f"{new}: columns gone: {', '.join(missing)}"]
    if len(ra) != len(rb):
        return [f"{new}: {len(rb) - 1} rows, {old} has {len(ra) - 1}"]
    where = [rb[0].index(c) for c in ra[0]]
    for line, (row_a, row_b) in enumerate(zip(ra[1:], rb[1:]), start=2):
        for name, i, cell in zip(ra[0], where, row_a):
            if row_b[i] != cell:
                return [f"{new}:{line}: {name} = {row_b[i]}, was {cell}"]
    return []


def compare_json(old, new, where: str) -> list:
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key, value in old.items():
            if key not in new:
                out.append(f"{where}.{key}: gone")
            else:
                out += compare_json(value, new[key], f"{where}.{key}")
        return out
    return [] if old == new else [f"{where}: {json.dumps(new)[:80]}, was {json.dumps(old)[:80]}"]


def compare_run(old: Path, new: Path) -> list:
    if not (new / "summary.json").exists():
        return [f"{new}: no run directory"]
    out = []
    for name in ("timeseries.csv", "cycles.csv"):
        out += compare_csv(old / name, new / name)
    out += compare_json(json.loads((old / "summary.json").read_text()), json.loads((new / "summary.json").read_text()),
                        str(new / "summary.json"))
    if (old / "scenario.yaml").read_bytes() != (new / "scenario.yaml").read_bytes():
        out.append(f"{new / 'scenario.yaml'}: differs")
    return out


def main(argv: list) -> int:
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    old_root, new_root = Path(argv[1]), Path(argv[2])
    runs = sorted(p.parent for p in old_root.rglob("summary.json"))
    if not runs:
        print(f"compare_runs: no run directory under {old_root}", file=sys.stderr)
        return 2
    problems = []
    for run in runs:
        problems += compare_run(run, new_root / run.relative_to(old_root))
    for p in problems:
        print(p)
    print(f"compare_runs: {len(runs)} run directories, {len(problems)} differences")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
