#!/usr/bin/python3
"""Plot a run's statistics.txt (and its timesteps.txt, if beside it) against simulated time.

usage: tools/plot_statistics.py RUN_DIR/statistics.txt -o statistics.png

Panels: the relative total-energy error E/E0 - 1 (synchronised rows, where every particle's state
is at the row's time, as filled dots; the others as open circles); kinetic and thermal energy;
and, from timesteps.txt, the step dt and the particles updated per step. Prints the final energy
error of the last synchronised row, which is the run's "conservation:" figure at its end.
"""
import argparse
import os
import sys

import numpy as np


def read_rows(path, columns):
    try:
        rows = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError) as e:
        raise SystemExit(f"plot_statistics.py: {path}: cannot read ({e})")
    if rows.shape[0] == 0 or rows.shape[1] < columns:
        raise SystemExit(f"plot_statistics.py: {path}: expected rows of at least {columns} columns")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("statistics", help="a run's statistics.txt")
    ap.add_argument("-o", "--output", required=True, help="output PNG")
    a = ap.parse_args()
    s = read_rows(a.statistics, 11)
    t, sync, kin, therm, total = s[:, 1], s[:, 2] > 0, s[:, 3], s[:, 4], s[:, 5]
    dE = total / total[0] - 1
    steps_path = os.path.join(os.path.dirname(os.path.abspath(a.statistics)), "timesteps.txt")
    steps = read_rows(steps_path, 10) if os.path.exists(steps_path) else None

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = 3 if steps is not None else 2
    fig, ax = plt.subplots(panels, 1, figsize=(7, 2.6 * panels), sharex=True)
    ax[0].plot(t, dE, "-", color="0.7", lw=0.8)
    ax[0].plot(t[sync], dE[sync], "o", color="C0", ms=4, label="synchronised")
    ax[0].plot(t[~sync], dE[~sync], "o", mfc="none", color="C0", ms=3, label="between synchronisations")
    ax[0].axhline(0, color="k", lw=0.5)
    ax[0].set_ylabel("E / E0 - 1")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, kin, label="kinetic")
    ax[1].plot(t, therm, label="thermal")
    ax[1].plot(t, total, "k", lw=0.8, label="total")
    ax[1].set_ylabel("energy")
    ax[1].legend(fontsize=8)
    if steps is not None:
        ax[2].semilogy(steps[:, 1], steps[:, 2], color="C2", lw=0.8)
        ax[2].set_ylabel("dt", color="C2")
        twin = ax[2].twinx()
        twin.semilogy(steps[:, 1], np.maximum(steps[:, 5], 1), ".", color="C3", ms=2)
        twin.set_ylabel("particles updated", color="C3")
    ax[-1].set_xlabel("time")
    fig.suptitle(os.path.dirname(os.path.abspath(a.statistics)), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    last = np.flatnonzero(sync)[-1]
    print(f"{a.statistics}: {len(t)} rows to t = {t[-1]:.6g}; E/E0 - 1 = {dE[last]:.3e} at t = {t[last]:.6g} "
          f"(last synchronised row); plot {a.output}")


if __name__ == "__main__":
    sys.exit(main())
