#!/usr/bin/python3
"""Plot a Sod shock-tube snapshot: density, pressure, v_x and entropy A = P / rho^gamma
against x (particles as dots) with the exact solution (line).

The exact line covers the whole periodic tube: the Sod problem at x = 0.5 for
0.25 <= x <= 0.75, and its reversed image at x = 0 = 1 outside; this is exact until the
waves of the two problems meet (t < ~0.19 for gamma 5/3).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from score_sod import SOD, parse_gamma, read_snapshot  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "exact"))
import riemann  # noqa: E402


def exact_periodic(x, t, gamma):
    """Exact (rho, P, v) on [0, 1] for the tube with contacts at 0.5 and 0 = 1."""
    rev = SOD[3:] + SOD[:3]
    mid = (x >= 0.25) & (x <= 0.75)
    with np.errstate(divide="ignore", invalid="ignore"):
        if t > 0:
            xi = np.where(mid, (x - 0.5) / t, np.where(x < 0.25, x, x - 1.0) / t)
        else:
            xi = np.where(mid, np.where(x < 0.5, -np.inf, np.inf), np.where(x < 0.25, np.inf, -np.inf))
    rho, u, p = riemann.sample(xi, *SOD, gamma)
    r2, u2, p2 = riemann.sample(xi, *rev, gamma)
    return np.where(mid, rho, r2), np.where(mid, p, p2), np.where(mid, u, u2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("snapshot")
    ap.add_argument("-o", "--output", required=True, help="output PNG")
    ap.add_argument("--gamma", type=parse_gamma, default=5 / 3, help="adiabatic index (default 5/3)")
    a = ap.parse_args()
    try:
        s = read_snapshot(a.snapshot)
    except ValueError as e:
        sys.exit(f"plot_sod.py: error: {e}")
    x = s["x"][:, 0]
    A = s.get("A", s["P"] / s["rho"] ** a.gamma)
    xe = np.linspace(0.0, s["box"][0], 4001)
    re, pe, ve = exact_periodic(xe, s["t"], a.gamma)
    panels = [("density", s["rho"], re), ("pressure", s["P"], pe),
              ("velocity $v_x$", s["v"][:, 0], ve), ("entropy $P/\\rho^\\gamma$", A, pe / re ** a.gamma)]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, (name, q, qe) in zip(axes.flat, panels):
        ax.plot(x, q, ".", ms=1, color="C0", alpha=0.5, rasterized=True, label="particles")
        ax.plot(xe, qe, "-", lw=1, color="k", label="exact")
        ax.set_ylabel(name)
    for ax in axes[1]:
        ax.set_xlabel("x")
    axes[0, 0].legend(loc="best", markerscale=8)
    fig.suptitle(f"Sod shock tube: t = {s['t']:.4g}, N = {len(x)}")
    fig.tight_layout()
    try:
        fig.savefig(a.output, dpi=120)
    except OSError as e:
        sys.exit(f"plot_sod.py: error: {e}")
    print(a.output)


if __name__ == "__main__":
    main()
