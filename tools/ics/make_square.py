#!/usr/bin/python3
"""Saitoh & Makino (2013) square test (2D) in a periodic unit box, SWIFT type-3 HDF5.

rho = 4 inside the square 0.25 < x, y < 0.75, rho = 1 outside, P = 2.5 everywhere, v = 0,
equal masses m = 4 / res^2.
Square: res/2 x res/2 lattice, spacing dx = 1/res, points at 0.25 + (i + 0.5) dx.
Outside: the points of the res/2 x res/2 lattice of spacing 2 dx (points at (i + 0.5) 2 dx)
  that lie outside the square ((res/2)^2 - (res/4)^2 of them); res must be a multiple of 8 so that
  the square's edges fall midway between lattice rows of both lattices.
h = 1.2348 x local spacing, u = 2.5 / ((gamma - 1) rho).
Order and IDs: the square's particles first, IDs 1..(res/2)^2 = 4 N / 7, then the outside
  ones; tools/score.py square uses this rule to find the dense particles.
"""
import numpy as np

from ic_common import ETA, GAMMA, Parser, add_output, lattice, parse_gamma, write

PROG = "make_square.py"
RHO_IN, RHO_OUT, P = 4.0, 1.0, 2.5
LO, HI = 0.25, 0.75


def square_ic(res, gamma=GAMMA):
    if res < 8 or res % 8:
        raise ValueError(f"--res must be a positive multiple of 8, got {res}")
    dx = 1.0 / res
    p_in = lattice([res // 2] * 2, dx, origin=[LO, LO])
    p_all = lattice([res // 2] * 2, 2 * dx)
    inside = np.all((p_all[:, :2] > LO) & (p_all[:, :2] < HI), axis=1)
    p_out = p_all[~inside]
    pos = np.vstack([p_in, p_out])
    n_in, n_out = len(p_in), len(p_out)
    m = RHO_IN * dx**2
    h = np.concatenate([np.full(n_in, ETA * dx), np.full(n_out, ETA * 2 * dx)])
    u = np.concatenate([np.full(n_in, P / ((gamma - 1) * RHO_IN)), np.full(n_out, P / ((gamma - 1) * RHO_OUT))])
    return pos, np.zeros_like(pos), np.full(n_in + n_out, m), h, u, n_in


def main():
    ap = Parser(__doc__, prog=PROG)
    ap.add_argument("--res", type=int, required=True,
                    help="lattice points per unit length inside the square (multiple of 8; N = 7 res^2 / 16)")
    ap.add_argument("--gamma", type=parse_gamma, default=GAMMA, help="adiabatic index (default 5/3)")
    add_output(ap)
    a = ap.parse_args()
    try:
        pos, vel, m, h, u, n_in = square_ic(a.res, a.gamma)
    except ValueError as e:
        ap.error(str(e))
    write(PROG, a.output, pos, vel, m, h, u, 1.0, 2)
    print(f"{n_in} particles in the square (IDs 1..{n_in})")


if __name__ == "__main__":
    main()
