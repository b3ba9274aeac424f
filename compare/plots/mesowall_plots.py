"""Shared helpers of the mesowall plotting scripts: read the CSV/JSON outputs
(conventions §6), pick the quantities to show, save PNG + SVG. Reads only CSV and JSON; needs
matplotlib (Debian's python3-matplotlib, run with /usr/bin/python3)."""

import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
# The SVG element ids from a fixed salt (not a fresh random one per run): the same figure gives
# the same file.
matplotlib.rcParams["svg.hashsalt"] = "mesowall"
import matplotlib.pyplot as plt  # noqa: E402

# Continuum models drawn as curves, in drawing order, with their labels and styles.
CURVES = [
    ("membrane", "GOH membrane", dict(color="black", linestyle="-", linewidth=1.6)),
    ("cauchy_born", "Cauchy-Born membrane (DPD lattice)", dict(color="tab:orange", linestyle="--", linewidth=1.6)),
    ("thickwall", "thick wall", dict(color="tab:blue", linestyle=":", linewidth=1.8)),
    ("fe", "FE (deal.II)", dict(color="tab:green", linestyle="-.", linewidth=1.4)),
]
POINTS = [
    ("dpd", "DPD", dict(color="tab:red", marker="o", linestyle="none", markersize=5, markerfacecolor="none")),
    ("dpd_calibrated", "DPD (calibrated)", dict(color="tab:purple", marker="s", linestyle="none", markersize=4, markerfacecolor="none")),
]
# Quantities shown in the paper-style figures, in order.
QUANTITIES = ["lambda_theta", "lambda_z", "lambda_x", "lambda_y", "outer_diameter_mm", "axial_force_mN"]
LABELS = {
    "lambda_theta": r"$\lambda_\theta$",
    "lambda_z": r"$\lambda_z$",
    "lambda_x": r"$\lambda_x$",
    "lambda_y": r"$\lambda_y$",
    "outer_diameter_mm": "outer diameter (mm)",
    "axial_force_mN": "axial force (mN)",
    "r_in_mm": "inner radius (mm)",
    "thickness_mm": "thickness (mm)",
    "P_kPa": "pressure (kPa)",
    "P_mmHg": "pressure (mmHg)",
    "F_mN": "force (mN)",
}
# Quantities whose error is taken relative to their range (they pass through zero).
RANGE_NORMED = {"axial_force_mN"}


def read_csv(path):
    """Returns (columns, dict column -> list of floats) of a CSV file, or None if it is absent."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return None
    cols = rows[0]
    data = {c: [] for c in cols}
    for r in rows[1:]:
        if len(r) != len(cols):
            continue
        for c, v in zip(cols, r):
            try:
                data[c].append(float(v))
            except ValueError:
                data[c].append(v)
    return cols, data


def read_json(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def load_models(case_dir):
    """dict model -> (columns, data) for every model CSV present in a case folder."""
    out = {}
    for name, _, _ in CURVES + POINTS:
        t = read_csv(os.path.join(case_dir, name + ".csv"))
        if t is not None and t[1][t[0][0]]:
            out[name] = t
    return out


def interp(x, xs, ys):
    """Linear interpolation (xs increasing); NaN outside."""
    if not xs or x < xs[0] - 1e-12 * max(1.0, abs(xs[-1])) or x > xs[-1] + 1e-12 * max(1.0, abs(xs[-1])):
        return float("nan")
    for i in range(len(xs) - 1):
        if xs[i] <= x <= xs[i + 1]:
            if xs[i + 1] == xs[i]:
                return ys[i]
            t = (x - xs[i]) / (xs[i + 1] - xs[i])
            return (1 - t) * ys[i] + t * ys[i + 1]
    return ys[-1] if abs(x - xs[-1]) < 1e-9 else float("nan")


def is_constant(values, tol=1e-12):
    vals = [v for v in values if isinstance(v, float) and math.isfinite(v)]
    return not vals or max(vals) - min(vals) <= tol * max(1.0, max(abs(v) for v in vals))


def shown_quantities(models):
    """The QUANTITIES that some model has and that vary along the load path."""
    out = []
    for q in QUANTITIES:
        for _, (cols, data) in models.items():
            if q in cols and not is_constant(data[q]):
                out.append(q)
                break
    return out


def save(fig, path_no_ext):
    fig.savefig(path_no_ext + ".png", dpi=130, bbox_inches="tight")
    fig.savefig(path_no_ext + ".svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    return path_no_ext + ".png"


def finish_error_plot(fig, ax, csv_path, title=None):
    """Common end of the log-log error plots of one CSV: y label, grid, legend, title (default:
    the CSV's name), PNG + SVG beside the CSV; returns the PNG's path."""
    ax.set_ylabel("max relative error")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    ax.set_title(title or os.path.splitext(os.path.basename(csv_path))[0], fontsize=9)
    return save(fig, os.path.splitext(csv_path)[0])
