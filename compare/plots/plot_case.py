#!/usr/bin/python3
"""Paper-style figure and difference plot of one case folder (conventions §6 outputs).

Usage: /usr/bin/python3 compare/plots/plot_case.py RESULTS/<case> [...]
Writes <case>/figure.{png,svg} (DPD points over the continuum curves: GOH membrane, Cauchy-Born
membrane, thick wall, FE) and <case>/difference.{png,svg} (each model minus the GOH membrane,
relative; forces relative to their range)."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesowall_plots as mp  # noqa: E402
from mesowall_plots import plt  # noqa: E402


def plot_case(case_dir):
    models = mp.load_models(case_dir)
    if not models:
        print(f"plot_case: no model CSV in {case_dir}", file=sys.stderr)
        return []
    name = os.path.basename(os.path.normpath(case_dir))
    qs = mp.shown_quantities(models)
    if not qs:
        print(f"plot_case: nothing varies in {case_dir}", file=sys.stderr)
        return []
    load = next(iter(models.values()))[0][0]
    written = []

    # Paper-style figure.
    fig, axes = plt.subplots(1, len(qs), figsize=(4.2 * len(qs), 3.6), squeeze=False)
    for ax, q in zip(axes[0], qs):
        for key, label, style in mp.CURVES + mp.POINTS:
            if key not in models:
                continue
            cols, data = models[key]
            if q not in cols or cols[0] != load:
                continue
            ax.plot(data[load], data[q], label=label, **style)
        ax.set_xlabel(mp.LABELS.get(load, load))
        ax.set_ylabel(mp.LABELS.get(q, q))
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(name, fontsize=10)
    written.append(mp.save(fig, os.path.join(case_dir, "figure")))

    # Difference plot against the GOH membrane (or the first curve present).
    ref_key = next((k for k, _, _ in mp.CURVES if k in models), None)
    if ref_key is not None:
        rcols, rdata = models[ref_key]
        fig, axes = plt.subplots(1, len(qs), figsize=(4.2 * len(qs), 3.4), squeeze=False)
        for ax, q in zip(axes[0], qs):
            if q not in rcols:
                continue
            rng = max(rdata[q]) - min(rdata[q])
            for key, label, style in mp.CURVES + mp.POINTS:
                if key == ref_key or key not in models:
                    continue
                cols, data = models[key]
                if q not in cols or cols[0] != load:
                    continue
                xs, ds = [], []
                for x, v in zip(data[load], data[q]):
                    r = mp.interp(x, rdata[load], rdata[q])
                    if not math.isfinite(r):
                        continue
                    scale = rng if q in mp.RANGE_NORMED else abs(r)
                    if scale > 0:
                        xs.append(x)
                        ds.append(100.0 * (v - r) / scale)
                if xs:
                    st = dict(style)
                    if st.get("linestyle") == "none":
                        st["linestyle"] = "-"
                        st["linewidth"] = 0.8
                    ax.plot(xs, ds, label=label, **st)
            ax.axhline(0.0, color="black", linewidth=0.8)
            ax.set_xlabel(mp.LABELS.get(load, load))
            norm = "% of range" if q in mp.RANGE_NORMED else "%"
            ax.set_ylabel(f"Δ {mp.LABELS.get(q, q)} ({norm})")
            ax.grid(alpha=0.3)
        axes[0][0].legend(fontsize=7)
        fig.suptitle(f"{name}: difference to the {ref_key} solution", fontsize=10)
        written.append(mp.save(fig, os.path.join(case_dir, "difference")))
    return written


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for d in argv[1:]:
        for p in plot_case(d):
            print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
