#!/usr/bin/python3
"""DPD and FE cohesive-zone curves of one peel case side by side, force against grip displacement.

usage:
  plot_peel_fe.py DIR/<case> [--balance F] [--experiment MEAN SD] [--source TEXT] [--out PNG]

Left panel: the DPD seeds (peel_seed*.csv, thin) and their ensemble mean (peel.csv); right
panel: the FE curve (fe.csv). Both panels draw the energy-balance value F (dashed) and the
experimental band MEAN +- SD (grey) if given. Writes DIR/<case>/peel_fe_vs_dpd.png unless --out
is given. Without matplotlib it prints "plot_peel_fe: skipped (...)" and exits 0.
"""
import csv
import glob
import os
import sys

FORCE = "peel_force_per_width_mN_per_mm"
GRIP = "grip_displacement_mm"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    cols = {h: [] for h in rows[0]}
    for r in rows[1:]:
        for h, v in zip(rows[0], r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return cols


def parse(argv):
    opts = {"dir": argv[1], "balance": None, "band": None, "source": "experiment", "out": None}
    i = 2
    while i < len(argv):
        a = argv[i]
        if a == "--balance":
            opts["balance"] = float(argv[i + 1])
            i += 2
        elif a == "--experiment":
            opts["band"] = (float(argv[i + 1]), float(argv[i + 2]))
            i += 3
        elif a == "--source":
            opts["source"] = argv[i + 1]
            i += 2
        elif a == "--out":
            opts["out"] = argv[i + 1]
            i += 2
        else:
            raise ValueError("unknown argument " + a)
    if opts["out"] is None:
        opts["out"] = os.path.join(opts["dir"], "peel_fe_vs_dpd.png")
    return opts


def references(ax, opts):
    if opts["band"]:
        m, s = opts["band"]
        ax.axhspan(m - s, m + s, color="0.88", label=opts["source"] + " (mean ± SD)")
        ax.axhline(m, color="0.6", lw=1)
    if opts["balance"]:
        ax.axhline(opts["balance"], color="k", ls="--", lw=1,
                   label="energy balance %.3g mN/mm" % opts["balance"])


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    opts = parse(argv)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print("plot_peel_fe: skipped (no matplotlib: %s)" % e)
        return 0
    d = opts["dir"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    seeds = sorted(glob.glob(os.path.join(d, "peel_seed*.csv")))
    for k, p in enumerate(seeds):
        c = read_csv(p)
        left.plot(c[GRIP], c[FORCE], color="tab:blue", lw=0.5, alpha=0.5,
                  label="seeds" if k == 0 else None)
    if os.path.exists(os.path.join(d, "peel.csv")):
        c = read_csv(os.path.join(d, "peel.csv"))
        left.plot(c[GRIP], c[FORCE], color="tab:blue", lw=2, label="ensemble mean")
    else:
        left.text(0.5, 0.5, "no DPD run in this folder", transform=left.transAxes, ha="center")
    if os.path.exists(os.path.join(d, "fe.csv")):
        c = read_csv(os.path.join(d, "fe.csv"))
        right.plot(c[GRIP], c[FORCE], color="tab:red", lw=2, marker=".", ms=3,
                   label="FE cohesive zone")
    else:
        right.text(0.5, 0.5, "no FE run in this folder", transform=right.transAxes, ha="center")
    for ax, title in ((left, "DPD"), (right, "FE")):
        references(ax, opts)
        ax.set_xlabel("grip displacement (mm)")
        ax.set_title(title)
        ax.legend(fontsize=8, loc="lower right")
    left.set_ylabel("peel force per width (mN/mm)")
    fig.suptitle(os.path.basename(os.path.normpath(d)))
    fig.tight_layout()
    fig.savefig(opts["out"], dpi=130)
    print("wrote " + opts["out"])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
