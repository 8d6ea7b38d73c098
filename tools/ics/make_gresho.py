#!/usr/bin/python3
"""Gresho-Chan vortex ICs (2D) in a periodic unit box, SWIFT type-3 HDF5.

Lattice: res^2 particles on a cell-centred square lattice, spacing dx = 1 / res, rho = 1,
equal masses m = dx^2, h = 1.2348 dx, IDs 1..N (x slowest). Centre (0.5, 0.5), r the
distance to it; the stationary profile (tools/exact/gresho.py):
    v_phi(r) = 5 r                              r < 0.2
               2 - 5 r                          0.2 <= r < 0.4
               0                                r >= 0.4
    P(r)     = 5 + 12.5 r^2                     r < 0.2
               9 + 12.5 r^2 - 20 r + 4 ln(5 r)  0.2 <= r < 0.4
               3 + 4 ln 2                       r >= 0.4
v = v_phi (-dy, dx) / r, u = P / ((gamma - 1) rho).
"""
import os
import sys

import numpy as np

from ic_common import ETA, GAMMA, Parser, add_output, lattice, parse_gamma, write

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "exact"))
import gresho  # noqa: E402

PROG = "make_gresho.py"


def gresho_ic(res, gamma=GAMMA):
    if res < 4:
        raise ValueError(f"--res must be >= 4, got {res}")
    dx = 1.0 / res
    pos = lattice([res, res], dx)
    n = len(pos)
    d = pos[:, :2] - 0.5
    r = np.hypot(d[:, 0], d[:, 1])
    vphi, P = gresho.profile(r)
    vel = np.zeros((n, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        vel[:, 0] = np.where(r > 0, -vphi * d[:, 1] / r, 0.0)
        vel[:, 1] = np.where(r > 0, vphi * d[:, 0] / r, 0.0)
    return pos, vel, np.full(n, dx**2), np.full(n, ETA * dx), P / ((gamma - 1) * gresho.RHO)


def main():
    ap = Parser(__doc__, prog=PROG)
    ap.add_argument("--res", type=int, required=True, help="lattice points per unit length (N = res^2)")
    ap.add_argument("--gamma", type=parse_gamma, default=GAMMA, help="adiabatic index (default 5/3)")
    add_output(ap)
    a = ap.parse_args()
    try:
        pos, vel, m, h, u = gresho_ic(a.res, a.gamma)
    except ValueError as e:
        ap.error(str(e))
    write(PROG, a.output, pos, vel, m, h, u, 1.0, 2)


if __name__ == "__main__":
    main()
