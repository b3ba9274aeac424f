#!/usr/bin/python3
"""Plots of the peel (delamination) cases, paper figures 6-8.

usage:
  plot_peel.py case DIR/<case>    peel_force.png (every seed thin, ensemble mean thick) and
                                  peel_strip.png (snapshot strip, side view, coloured by layer)
  plot_peel.py figures DIR        DIR/peel_<figure>.png for every figure group of the case
                                  folders DIR/*/summary.json (fig7: one panel per fibre angle,
                                  like the paper; fig8a, fig8b: the ensemble means overlaid)
"""
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORCE = "peel_force_per_width_mN_per_mm"
LENGTH = "delamination_length_mm"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = {h: [] for h in head}
    for r in rows[1:]:
        for h, v in zip(head, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return cols


def summary(case_dir):
    with open(os.path.join(case_dir, "summary.json")) as f:
        return json.load(f)


def draw_ensemble(ax, case_dir, colour, label, seeds=True):
    s = summary(case_dir)
    if seeds:
        for r in s["runs"]:
            t = read_csv(os.path.join(case_dir, r["csv"]))
            ax.plot(t[LENGTH], t[FORCE], color=colour, lw=0.6, alpha=0.35)
    m = read_csv(os.path.join(case_dir, "peel.csv"))
    ax.plot(m[LENGTH], m[FORCE], color=colour, lw=2.0, label=label)
    ax.axhline(s["energy_balance_force_mN_per_mm"], color=colour, ls=":", lw=1.0)
    return s


def style(ax, title):
    ax.set_xlabel("delamination length (mm)")
    ax.set_ylabel("peel force / width (mN/mm)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def plot_case(case_dir):
    s = summary(case_dir)
    fig, ax = plt.subplots(figsize=(6, 4))
    draw_ensemble(ax, case_dir, "tab:red", "mean of %d seeds" % s["n_seeds"])
    ax.plot([], [], color="tab:red", lw=0.6, alpha=0.35, label="single seeds")
    ax.plot([], [], color="tab:red", ls=":", label="energy balance G/2")
    style(ax, s["description"])
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(case_dir, "peel_force.png"), dpi=130)
    plt.close(fig)
    # snapshot strip like figure 6: side view (y, z) of the matrix particles, by layer
    snaps = sorted(glob.glob(os.path.join(case_dir, "snapshots", "peel_seed*_snapshot*.csv")))
    if not snaps:
        return
    first_seed = os.path.basename(snaps[0]).split("_snapshot")[0]
    snaps = [p for p in snaps if os.path.basename(p).startswith(first_seed + "_")]
    n = len(snaps)
    fig, axes = plt.subplots(1, n, figsize=(1.9 * n, 3.2), sharey=True)
    if n == 1:
        axes = [axes]
    data = [read_csv(p) for p in snaps]
    zmin = min(min(d["z"]) for d in data)
    zmax = max(max(d["z"]) for d in data)
    ymin = min(min(d["y"]) for d in data)
    ymax = max(max(d["y"]) for d in data)
    for k, (ax, d) in enumerate(zip(axes, data)):
        for layer, colour in ((0, "tab:blue"), (1, "tab:red")):
            ys = [y for y, l, kd in zip(d["y"], d["layer"], d["kind"]) if l == layer and kd == 0]
            zs = [z for z, l, kd in zip(d["z"], d["layer"], d["kind"]) if l == layer and kd == 0]
            ax.scatter(ys, zs, s=0.3, color=colour, rasterized=True)
        ax.set_xlim(ymin - 0.3, ymax + 0.3)
        ax.set_ylim(zmin - 0.3, zmax + 0.3)
        ax.set_aspect("equal")
        ax.set_title("%d" % k, fontsize=8)
        ax.set_xlabel("y (mm)", fontsize=7)
        ax.tick_params(labelsize=6)
    axes[0].set_ylabel("z (mm)", fontsize=7)
    fig.suptitle("%s, %s: layer 0 blue, layer 1 red (matrix particles)"
                 % (s["case"], first_seed.replace("peel_", "")), fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(case_dir, "peel_strip.png"), dpi=130)
    plt.close(fig)


def plot_figures(root):
    groups = {}
    for sj in sorted(glob.glob(os.path.join(root, "*", "summary.json"))):
        try:
            s = summary(os.path.dirname(sj))
        except (OSError, ValueError):
            continue
        if "figures" not in s or "runs" not in s:
            continue
        for fg in s["figures"]:
            groups.setdefault(fg, []).append(os.path.dirname(sj))
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    for fg, dirs in groups.items():
        if fg == "fig7":
            dirs = sorted(dirs, key=lambda d: summary(d)["alpha_deg"])
            fig, axes = plt.subplots(1, len(dirs), figsize=(5.5 * len(dirs), 4), sharey=True)
            if len(dirs) == 1:
                axes = [axes]
            for k, (ax, d) in enumerate(zip(axes, dirs)):
                s = draw_ensemble(ax, d, "tab:red", "mean of %d seeds" % s_len(d))
                ax.plot([], [], color="tab:red", ls=":", label="energy balance G/2")
                style(ax, "(%s) fibres %g deg from the pulling direction"
                      % ("abcd"[k], s["alpha_deg"]))
                ax.legend(fontsize=8)
        else:
            key = {"fig8a": ("k_mm_mean", "mean k_mm %g N/m"),
                   "fig8b": ("l_crit_sd", "l_crit SD %g mm")}.get(fg)
            fig, ax = plt.subplots(figsize=(6, 4))
            for k, d in enumerate(sorted(dirs, key=lambda d: summary(d)[key[0]] if key else d)):
                s = summary(d)
                label = key[1] % s[key[0]] if key else s["label"]
                draw_ensemble(ax, d, colours[k % len(colours)], label, seeds=False)
            style(ax, "%s: ensemble means (dotted: energy balance G/2)" % fg)
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(root, "peel_%s.png" % fg), dpi=130)
        plt.close(fig)
        print("wrote", os.path.join(root, "peel_%s.png" % fg))


def s_len(d):
    return summary(d)["n_seeds"]


def main(argv):
    if len(argv) != 3 or argv[1] not in ("case", "figures"):
        sys.stderr.write(__doc__)
        return 2
    if argv[1] == "case":
        plot_case(argv[2])
    else:
        plot_figures(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
