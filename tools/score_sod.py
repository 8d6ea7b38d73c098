#!/usr/bin/python3
"""L1 errors of a Sod shock-tube snapshot against the exact Riemann solution
(a thin wrapper of `tools/score.py sod`, kept for its command line and output).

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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from score import SOD, parse_gamma, read_snapshot, score_sod, sod_exact  # noqa: E402,F401

score, exact = score_sod, sod_exact  # the names this module used to define
__all__ = ["SOD", "exact", "parse_gamma", "read_snapshot", "score"]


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
        r = score_sod(read_snapshot(a.snapshot), a.x0, a.xmin, a.xmax, a.gamma)
    except ValueError as e:
        sys.exit(f"score_sod.py: error: {e}")
    if a.json:
        print(json.dumps(r))
    else:
        print(f"t = {r['t']:.6g}, {r['n']} particles in [{a.xmin}, {a.xmax}]")
        print(f"L1_rho = {r['L1_rho']:.6e}\nL1_P   = {r['L1_P']:.6e}\nL1_v   = {r['L1_v']:.6e}")


if __name__ == "__main__":
    main()
