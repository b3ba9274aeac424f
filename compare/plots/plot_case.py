#!/usr/bin/python3
"""Paper-style figure and difference plot of one case folder (SPEC §6 outputs).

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


AXIAL = "axial_force_mN"
MMHG_KPA = 0.133322


def open_tube_scale(models, load):
    """For an open tube (the membrane's axial force is zero by definition along a pressure path):
    a function (model data, row) -> pi r_in^2 P (mN), the pressure's end force on the lumen, to
    judge the residual axial force by; None otherwise."""
    if load not in ("P_kPa", "P_mmHg"):
        return None
    ref = models.get("membrane") or models.get("thickwall")
    if ref is None or AXIAL not in ref[0] or "r_in_mm" not in ref[0]:
        return None
    if any(abs(v) > 1e-9 for v in ref[1][AXIAL]):
        return None
    unit = MMHG_KPA if load == "P_mmHg" else 1.0

    def scale(data, k):
        P = data[load][k] * unit
        r = data["r_in_mm"][k] if "r_in_mm" in data else mp.interp(
            data[load][k], ref[1][load], ref[1]["r_in_mm"])
        return math.pi * r * r * P

    return scale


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
    axial_scale = open_tube_scale(models, load)
    axial_label = r"axial force (% of $\pi r_\mathrm{in}^2 P$)"

    def normalised(data, q):
        """(x, y) of a curve; an open tube's axial force in % of pi r_in^2 P (P > 0 only)."""
        if q != AXIAL or axial_scale is None:
            return data[load], data[q]
        xs, ys = [], []
        for k, (x, v) in enumerate(zip(data[load], data[q])):
            sc = axial_scale(data, k)
            if sc > 0 and math.isfinite(sc):
                xs.append(x)
                ys.append(100.0 * v / sc)
        return xs, ys

    # Paper-style figure.
    fig, axes = plt.subplots(1, len(qs), figsize=(4.2 * len(qs), 3.6), squeeze=False)
    for ax, q in zip(axes[0], qs):
        for key, label, style in mp.CURVES + mp.POINTS:
            if key not in models:
                continue
            cols, data = models[key]
            if q not in cols or cols[0] != load:
                continue
            ax.plot(*normalised(data, q), label=label, **style)
        ax.set_xlabel(mp.LABELS.get(load, load))
        ax.set_ylabel(axial_label if q == AXIAL and axial_scale else mp.LABELS.get(q, q))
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
                for k, (x, v) in enumerate(zip(data[load], data[q])):
                    r = mp.interp(x, rdata[load], rdata[q])
                    if not math.isfinite(r):
                        continue
                    if q == AXIAL and axial_scale is not None:
                        scale = axial_scale(data, k)
                    else:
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
            if q == AXIAL and axial_scale is not None:
                ax.set_ylabel(r"Δ axial force (% of $\pi r_\mathrm{in}^2 P$)")
            else:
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
