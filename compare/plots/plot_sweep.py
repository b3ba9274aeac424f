#!/usr/bin/python3
"""Plots of the verification sweep (mesowall sweep).

usage: plot_sweep.py DIR/sweep
  sweep_errors.png (.svg): the DPD's max error against the reference per case, against the fibre
  angle (left) and per reported load against load / max load (right); the first stretch
  (lambda_theta, sheets lambda_x) and the second (lambda_z, lambda_y); filled marks at the
  paper's resolution, open marks at 4x the particles; the goals as dashed lines.
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mesowall_plots import read_csv, save  # noqa: E402

GOALS = {"err_1": 0.01, "err_2": 0.03}  # paper resolution; 4x: 0.01 for both


def finite(pairs):
    return [(x, y) for x, y in pairs
            if isinstance(x, float) and isinstance(y, float) and math.isfinite(y) and y > 0]


def panel(ax, xs, data, xlabel):
    for key, colour, label in (("err_1", "C0", "λθ (sheet λx)"), ("err_2", "C3", "λz (sheet λy)")):
        for suffix, filled in (("", True), ("_4x", False)):
            pts = finite(list(zip(xs, data.get(key + suffix, []))))
            if pts:
                ax.scatter([p[0] for p in pts], [100 * p[1] for p in pts], s=14,
                           facecolors=colour if filled else "none", edgecolors=colour,
                           label=label + (" 4x" if suffix else ""))
        ax.axhline(100 * GOALS[key], color=colour, ls="--", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("DPD max relative error (%)")
    ax.grid(alpha=0.3, which="both")


def main(sweep_dir):
    per_case = read_csv(os.path.join(sweep_dir, "sweep.csv"))
    per_load = read_csv(os.path.join(sweep_dir, "sweep_loads.csv"))
    if per_case is None or not per_case[1]["case"]:
        print("plot_sweep: no sweep.csv in", sweep_dir)
        return 1
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    panel(axes[0], per_case[1]["alpha_deg"], per_case[1], "fibre angle α (deg)")
    axes[0].set_title("per case, max over the load path", fontsize=9)
    if per_load is not None:
        panel(axes[1], per_load[1]["load_fraction"], per_load[1], "load / max load")
        axes[1].set_title("per reported load", fontsize=9)
    axes[0].legend(fontsize=7)
    print(save(fig, os.path.join(sweep_dir, "sweep_errors")))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
