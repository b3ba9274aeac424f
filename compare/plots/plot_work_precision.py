#!/usr/bin/python3
"""Work-precision plot (what accuracy costs in time) of one CSV with columns
series,parameter,value,n,wall_s,cpu_s,error (written by compare::write_work_precision_csv()).
The time axis is cpu_s (the run's CPU time = its wall time on an idle core; every model run is
single-threaded) when present, else wall_s.

Usage: /usr/bin/python3 compare/plots/plot_work_precision.py WP.csv [--title TEXT]
Writes WP.{png,svg}: error versus wall time, log-log, one line per series (e.g. "DPD particles",
"DPD tolerance", "FE Q1 refinement", "FE Q2 refinement"), points labelled with their parameter."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesowall_plots as mp  # noqa: E402
from mesowall_plots import plt  # noqa: E402


def plot_work_precision(path, title=None):
    t = mp.read_csv(path)
    if t is None:
        print(f"plot_work_precision: {path} missing", file=sys.stderr)
        return None
    cols, data = t
    series = []
    for s in data["series"]:
        if s not in series:
            series.append(s)
    tcol = "cpu_s" if "cpu_s" in cols else "wall_s"
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    markers = "osd^v<>"
    for i, s in enumerate(series):
        idx = [k for k, v in enumerate(data["series"]) if v == s
               and data[tcol][k] > 0 and data["error"][k] > 0 and math.isfinite(data["error"][k])]
        if not idx:
            continue
        xs = [data[tcol][k] for k in idx]
        ys = [data["error"][k] for k in idx]
        ax.loglog(xs, ys, marker=markers[i % len(markers)], label=s)
        for k, x, y in zip(idx, xs, ys):
            v = data["value"][k]
            txt = f"{data['parameter'][k]}={v:g}" if isinstance(v, float) else str(v)
            ax.annotate(txt, (x, y), fontsize=5, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("CPU time = idle-core wall time (s)" if tcol == "cpu_s" else "wall time (s)")
    return mp.finish_error_plot(fig, ax, path, title)


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    title = None
    paths = []
    i = 1
    while i < len(argv):
        if argv[i] == "--title" and i + 1 < len(argv):
            title = argv[i + 1]
            i += 2
            continue
        paths.append(argv[i])
        i += 1
    for p in paths:
        out = plot_work_precision(p, title)
        if out:
            print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
