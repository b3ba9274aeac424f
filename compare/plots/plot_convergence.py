#!/usr/bin/python3
"""Convergence plot of one study CSV (columns level, h_mm, n_<unit>, wall_s, error_<q>...; written
by compare::ConvergenceStudy::to_table()).

Usage: /usr/bin/python3 compare/plots/plot_convergence.py STUDY.csv [...]
Writes STUDY.{png,svg}: error versus unknowns (particles or DoFs), log-log, one line per quantity
with its least-squares order in h (error ~ C h^p; in the unknowns N ~ h^-2 the slope is -p/2)."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesowall_plots as mp  # noqa: E402
from mesowall_plots import plt  # noqa: E402


def fit_order(h, e):
    pts = [(math.log(a), math.log(b)) for a, b in zip(h, e) if a > 0 and b > 0 and math.isfinite(b)]
    if len(pts) < 2:
        return float("nan"), float("nan")
    n = len(pts)
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in pts)
    if sxx == 0:
        return float("nan"), float("nan")
    p = sxy / sxx
    return p, math.exp(my - p * mx)


def plot_convergence(path, title=None):
    t = mp.read_csv(path)
    if t is None:
        print(f"plot_convergence: {path} missing", file=sys.stderr)
        return None
    cols, data = t
    ncol = next((c for c in cols if c.startswith("n")), None)
    errs = [c for c in cols if c.startswith("error_")]
    if not errs or ncol is None:
        return None
    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    markers = "osd^v<>"
    for i, c in enumerate(errs):
        h, e, n = data["h_mm"], data[c], data[ncol]
        p, C = fit_order(h, e)
        q = c[len("error_"):]
        ax.loglog(n, e, marker=markers[i % len(markers)], label=f"{mp.LABELS.get(q, q)}: order {p:.2f} in h")
        if math.isfinite(p):
            ax.loglog(n, [C * x ** p for x in h], color="gray", linewidth=0.7, linestyle="--")
    ax.set_xlabel(ncol.replace("n_", "number of ").replace("_", " "))
    return mp.finish_error_plot(fig, ax, path, title)


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for p in argv[1:]:
        out = plot_convergence(p)
        if out:
            print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
