#!/usr/bin/python3
"""Histogram of peak / bound per sample for the validation study (docs/VALIDATION.md).

Reads the results.csv of each sweep directory given (made by
scripts/validation_study.sh) and draws one panel per scenario: the
distribution of peak_over_bound (peak V_sigma / V_M outside F for chapter 3,
peak ||e|| / e_M for chapter 4) per disturbance.scale, with the theorem's
bound at 1. Uses only the standard library, numpy and matplotlib (Debian's
python3-numpy, python3-matplotlib).

    /usr/bin/python3 scripts/validation_figure.py runs/validation/ch3-sim \
        runs/validation/ch4-reset -o docs/validation_histogram.png
"""

import argparse
import csv
import json
import os
import sys

import matplotlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))
from dwell._files import write_atomically  # noqa: E402  (standard library only)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

GRID_KEY = "disturbance.scale"
COLOURS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a"]


def fail(message):
    """One line on stderr and exit status 2 (a missing or malformed input file)."""
    print(f"validation_figure.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_sweep(directory):
    spec_path = os.path.join(directory, "sweep.json")
    results_path = os.path.join(directory, "results.csv")
    try:
        with open(spec_path, encoding="utf-8") as f:
            spec = json.load(f)
        with open(results_path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{e.filename}: {e.strerror} (expected a sweep directory made by scripts/validation_study.sh)")
    except json.JSONDecodeError as e:
        fail(f"{spec_path}: not valid JSON ({e})")
    except csv.Error as e:
        fail(f"{results_path}: not a CSV table ({e})")
    if not isinstance(spec, dict) or not isinstance(spec.get("scenario"), str):
        fail(f"{spec_path}: no \"scenario\" name; expected the sweep.json that `dwell sweep` writes")
    if not rows:
        fail(f"{results_path} has no rows")
    if GRID_KEY not in rows[0]:
        fail(f"{directory} is not a sweep over --grid {GRID_KEY}=...")
    if "peak_over_bound" not in rows[0]:
        fail(f"{results_path} has no peak_over_bound column")
    by_scale = {}
    for line, row in enumerate(rows, start=2):
        text = row["peak_over_bound"]
        try:
            value = float(text)
        except (TypeError, ValueError):
            fail(f"{results_path}:{line}: peak_over_bound = {text!r}; expected a number")
        try:
            float(row[GRID_KEY])
        except (TypeError, ValueError):
            fail(f"{results_path}:{line}: {GRID_KEY} = {row[GRID_KEY]!r}; expected a number")
        by_scale.setdefault(row[GRID_KEY], []).append(value)
    return spec, {k: np.array(v) for k, v in by_scale.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweeps", nargs="+", help="sweep directories (one panel each)")
    parser.add_argument("-o", "--output", default="docs/validation_histogram.png")
    args = parser.parse_args()

    fig, axes = plt.subplots(1, len(args.sweeps), figsize=(4.2 * len(args.sweeps), 3.2), squeeze=False)
    for ax, directory in zip(axes[0], args.sweeps):
        spec, by_scale = read_sweep(directory)
        scenario = spec["scenario"]
        chapter3 = scenario.startswith("ch3")
        everything = np.concatenate(list(by_scale.values()))
        top = max(1.1, float(everything.max()) * 1.05)
        bins = np.linspace(0.0, top, 60)
        for colour, (scale, values) in zip(COLOURS, sorted(by_scale.items(), key=lambda kv: float(kv[0]))):
            over = int(np.count_nonzero(values > 1.0))
            ax.hist(values, bins=bins, color=colour, alpha=0.6,
                    label=f"scale {scale}: peak > bound in {over}/{values.size}")
        ax.axvline(1.0, color="black", linewidth=1.0, linestyle="--")
        ax.set_yscale("log")
        ax.set_xlabel(r"peak $V_\sigma / V_M$ outside F" if chapter3 else r"peak $\|e\| / e_M$ outside F")
        ax.set_ylabel("samples")
        ax.set_title(f"{scenario}, {sum(v.size for v in by_scale.values())} samples", fontsize=10)
        ax.legend(fontsize=7, frameon=False, loc="upper right")
    fig.tight_layout()
    extension = os.path.splitext(args.output)[1].lstrip(".") or "png"
    write_atomically(args.output, lambda temporary: fig.savefig(temporary, dpi=90, format=extension))
    size_kb = os.path.getsize(args.output) / 1024
    print(f"{args.output}: {size_kb:.0f} KB")


if __name__ == "__main__":
    main()
