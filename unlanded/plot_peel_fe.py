#!/usr/bin/python3
"""DPD against the FE cohesive-zone reference of one peel case, force against grip displacement.

usage:
  plot_peel_fe.py DIR/<case> [--balance F] [--experiment MEAN SD] [--out PNG]

Reads DIR/<case>/peel.csv (the DPD ensemble mean) and peel_seed*.csv (thin), fe.csv (the FE
curve); draws the energy-balance value F (dashed) and the experimental band MEAN +- SD (grey)
if given. Writes DIR/<case>/peel_fe_vs_dpd.png unless --out is given.
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORCE = "peel_force_per_width_mN_per_mm"
GRIP = "grip_displacement_mm"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    cols = {h: [] for h in rows[0]}
    for r in rows[1:]:
        for h, v in zip(rows[0], r):
            cols[h].append(float(v))
    return cols


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    d = argv[1]
    balance = None
    band = None
    out = os.path.join(d, "peel_fe_vs_dpd.png")
    i = 2
    while i < len(argv):
        if argv[i] == "--balance":
            balance = float(argv[i + 1])
            i += 2
        elif argv[i] == "--experiment":
            band = (float(argv[i + 1]), float(argv[i + 2]))
            i += 3
        elif argv[i] == "--out":
            out = argv[i + 1]
            i += 2
        else:
            print("unknown argument " + argv[i])
            return 2
    fig, ax = plt.subplots(figsize=(7, 4.2))
    if band:
        ax.axhspan(band[0] - band[1], band[0] + band[1], color="0.85", label="experiment (mean ± SD)")
        ax.axhline(band[0], color="0.6", lw=1)
    for k, p in enumerate(sorted(glob.glob(os.path.join(d, "peel_seed*.csv")))):
        c = read_csv(p)
        ax.plot(c[GRIP], c[FORCE], color="tab:blue", lw=0.5, alpha=0.5,
                label="DPD seeds" if k == 0 else None)
    if os.path.exists(os.path.join(d, "peel.csv")):
        c = read_csv(os.path.join(d, "peel.csv"))
        ax.plot(c[GRIP], c[FORCE], color="tab:blue", lw=2, label="DPD ensemble mean")
    if os.path.exists(os.path.join(d, "fe.csv")):
        c = read_csv(os.path.join(d, "fe.csv"))
        ax.plot(c[GRIP], c[FORCE], color="tab:red", lw=2, label="FE cohesive zone")
    if balance:
        ax.axhline(balance, color="k", ls="--", lw=1, label="energy balance (extensible arms)")
    ax.set_xlabel("grip displacement (mm)")
    ax.set_ylabel("peel force per width (mN/mm)")
    ax.set_title(os.path.basename(os.path.normpath(d)))
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print("wrote " + out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
