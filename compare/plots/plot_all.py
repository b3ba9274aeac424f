#!/usr/bin/python3
"""Every plot of a results folder: for each case folder (one with model CSVs) its figure and
difference plot; every convergence_*.csv and work_precision*.csv found anywhere below; the
rendered walls of every case with a VTK series (render_walls.py: walls.png, peel_surface.png).

Usage: /usr/bin/python3 compare/plots/plot_all.py RESULTS_DIR
Prints the PNG paths it wrote, one per line."""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesowall_plots as mp  # noqa: E402
from plot_case import plot_case  # noqa: E402
from plot_convergence import plot_convergence  # noqa: E402
from plot_work_precision import plot_work_precision  # noqa: E402


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = argv[1]
    if not os.path.isdir(root):
        print(f"plot_all: {root} is not a folder", file=sys.stderr)
        return 2
    n = 0
    for dirpath, _, files in sorted(os.walk(root)):
        if mp.load_models(dirpath):
            for p in plot_case(dirpath):
                print(p)
                n += 1
        for f in sorted(files):
            path = os.path.join(dirpath, f)
            out = None
            if f.startswith("convergence") and f.endswith(".csv"):
                out = plot_convergence(path)
            elif f.startswith("work_precision") and f.endswith(".csv"):
                out = plot_work_precision(path)
            if out:
                print(out)
                n += 1
    render = os.path.join(os.path.dirname(os.path.abspath(__file__)), "render_walls.py")
    r = subprocess.run([sys.executable, render, root], capture_output=True, text=True)
    sys.stderr.write(r.stderr)
    for line in r.stdout.splitlines():
        print(line)
        n += 1
    if r.returncode not in (0, 3):  # 3: nothing rendered, its note says which package is missing
        print(f"plot_all: render_walls.py failed (exit {r.returncode})", file=sys.stderr)
    print(f"plot_all: {n} figures", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
