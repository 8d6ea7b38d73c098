#!/usr/bin/python3
"""Noh implosion ICs in a periodic box [0, L]^D (D = 2 or 3; L = --box, default 1), SWIFT type-3 HDF5.

Lattice: (res L)^D particles on a cell-centred lattice, spacing dx = 1 / res, equal masses
m = rho0 dx^D (rho0 = 1), h = 1.2348 dx, IDs 1..N (x slowest).
Velocity: v = -r_hat (|v| = 1) towards the box centre c = (L/2, ..., L/2); v = 0 for a particle
exactly at the centre (only when res L is odd). Pressure: u = P0 / ((gamma - 1) rho0), P0 = 1e-6.

Validity in a periodic box: the gas streams away from the box faces, so the exact (infinite
domain) solution holds at radius r only while r + t < L/2, and the shocked region only while
t < L / (gamma + 1) (= 0.375 L for gamma 5/3). SWIFT's Noh_2D example runs to t = 0.6 in a box
of side 2: use --box 2 for that (tools/score.py noh checks this and refuses late snapshots).
"""
import numpy as np

from ic_common import ETA, GAMMA, Parser, add_output, lattice, parse_gamma, positive_float, write

PROG = "make_noh.py"


def noh_ic(dim, res, box=1.0, P0=1e-6, gamma=GAMMA, rho0=1.0):
    n_side = res * box
    if res < 2 or abs(n_side - round(n_side)) > 1e-9:
        raise ValueError(f"need --res >= 2 and res * box an integer, got res {res}, box {box}")
    n_side = int(round(n_side))
    dx = 1.0 / res
    pos = lattice([n_side] * dim, dx)
    n = len(pos)
    d = pos[:, :dim] - 0.5 * box
    r = np.linalg.norm(d, axis=1)
    vel = np.zeros((n, 3))
    inner = r > 1e-12 * box
    vel[inner, :dim] = -d[inner] / r[inner, None]
    m = rho0 * dx**dim
    u = P0 / ((gamma - 1) * rho0)
    return pos, vel, np.full(n, m), np.full(n, ETA * dx), np.full(n, u)


def main():
    ap = Parser(__doc__, prog=PROG)
    ap.add_argument("--dim", type=int, choices=(2, 3), required=True)
    ap.add_argument("--res", type=int, required=True, help="lattice points per unit length (N = (res L)^D)")
    ap.add_argument("--box", type=positive_float, default=1.0, help="box side L (default 1)")
    ap.add_argument("--P0", type=positive_float, default=1e-6, help="initial pressure (default 1e-6)")
    ap.add_argument("--gamma", type=parse_gamma, default=GAMMA, help="adiabatic index (default 5/3)")
    add_output(ap)
    a = ap.parse_args()
    try:
        pos, vel, m, h, u = noh_ic(a.dim, a.res, a.box, a.P0, a.gamma)
    except ValueError as e:
        ap.error(str(e))
    box = [a.box] * a.dim + [1.0] * (3 - a.dim)
    write(PROG, a.output, pos, vel, m, h, u, box, a.dim)


if __name__ == "__main__":
    main()
