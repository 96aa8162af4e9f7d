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

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

GRID_KEY = "disturbance.scale"
COLOURS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a"]


def read_sweep(directory):
    with open(os.path.join(directory, "sweep.json"), encoding="utf-8") as f:
        spec = json.load(f)
    with open(os.path.join(directory, "results.csv"), newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"validation_figure.py: {directory}/results.csv has no rows")
    if GRID_KEY not in rows[0]:
        sys.exit(f"validation_figure.py: {directory} is not a sweep over --grid {GRID_KEY}=...")
    by_scale = {}
    for row in rows:
        by_scale.setdefault(row[GRID_KEY], []).append(float(row["peak_over_bound"]))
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
    fig.savefig(args.output, dpi=90)
    size_kb = os.path.getsize(args.output) / 1024
    print(f"{args.output}: {size_kb:.0f} KB")


if __name__ == "__main__":
    main()
