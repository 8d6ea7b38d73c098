#!/usr/bin/python3
"""L1 errors of a Sod shock-tube snapshot against the exact Riemann solution.

Reads a SWIFT-layout snapshot (/Header Time, BoxSize; /PartType0 Coordinates, Densities,
Pressures, Velocities) and prints, for the particles with xmin <= x <= xmax,
  L1_q = mean_i |q_i - q_exact(x_i, t)|   for q = rho, P, v_x,
with the exact solution of the Riemann problem (rho 1, P 1 | rho 0.125, P 0.1, v 0) centred
at x0. The default window [0.25, 0.75] excludes the waves of the periodic image at x = 0 = 1
(valid while those have not reached the window, t < ~0.19 for gamma 5/3).
"""
import argparse
import json
import os
import sys
from fractions import Fraction

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "exact"))
import riemann  # noqa: E402

SOD = (1.0, 0.0, 1.0, 0.125, 0.0, 0.1)  # rhoL, uL, pL, rhoR, uR, pR


def parse_gamma(s):
    try:
        g = float(Fraction(s))
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"not a number: {s!r}")
    if g <= 1:
        raise argparse.ArgumentTypeError(f"gamma must be > 1, got {s}")
    return g


def read_snapshot(path):
    """Return dict t, box, x (N x 3), rho, P, v (N x 3), and A if Entropies is present."""
    try:
        with h5py.File(path, "r") as f:
            hd, g = f["Header"].attrs, f["PartType0"]
            d = dict(t=float(np.ravel(hd["Time"])[0]),
                     box=np.broadcast_to(np.asarray(hd["BoxSize"], float), (3,)),
                     x=g["Coordinates"][:], rho=g["Densities"][:], P=g["Pressures"][:],
                     v=g["Velocities"][:])
            if "Entropies" in g:
                d["A"] = g["Entropies"][:]
    except (OSError, KeyError) as e:
        raise ValueError(f"{path}: cannot read snapshot ({e})")
    n = len(d["rho"])
    if d["x"].shape != (n, 3) or d["v"].shape != (n, 3) or d["P"].shape != (n,):
        raise ValueError(f"{path}: inconsistent dataset shapes")
    return d


def exact(x, t, x0, gamma):
    """Exact (rho, P, v) at positions x for the Sod problem centred at x0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = (x - x0) / t if t > 0 else np.where(x < x0, -np.inf, np.inf)
    rho, u, p = riemann.sample(xi, *SOD, gamma)
    return rho, p, u


def score(snap, x0=0.5, xmin=0.25, xmax=0.75, gamma=5 / 3):
    x = snap["x"][:, 0]
    sel = (x >= xmin) & (x <= xmax)
    n = int(sel.sum())
    if n == 0:
        raise ValueError(f"no particles with {xmin} <= x <= {xmax}")
    rho, p, u = exact(x[sel], snap["t"], x0, gamma)
    return {"t": snap["t"], "n": n,
            "L1_rho": float(np.mean(np.abs(snap["rho"][sel] - rho))),
            "L1_P": float(np.mean(np.abs(snap["P"][sel] - p))),
            "L1_v": float(np.mean(np.abs(snap["v"][sel, 0] - u)))}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("snapshot")
    ap.add_argument("--x0", type=float, default=0.5, help="initial discontinuity (default 0.5)")
    ap.add_argument("--xmin", type=float, default=0.25)
    ap.add_argument("--xmax", type=float, default=0.75)
    ap.add_argument("--gamma", type=parse_gamma, default=5 / 3, help="adiabatic index (default 5/3)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args()
    if a.xmin >= a.xmax:
        ap.error("--xmin must be smaller than --xmax")
    try:
        r = score(read_snapshot(a.snapshot), a.x0, a.xmin, a.xmax, a.gamma)
    except ValueError as e:
        sys.exit(f"score_sod.py: error: {e}")
    if a.json:
        print(json.dumps(r))
    else:
        print(f"t = {r['t']:.6g}, {r['n']} particles in [{a.xmin}, {a.xmax}]")
        print(f"L1_rho = {r['L1_rho']:.6e}\nL1_P   = {r['L1_P']:.6e}\nL1_v   = {r['L1_v']:.6e}")


if __name__ == "__main__":
    main()
