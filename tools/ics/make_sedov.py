#!/usr/bin/python3
"""Sedov-Taylor blast wave ICs in a periodic unit box [0, 1]^D (D = 2 or 3), SWIFT type-3 HDF5.

Lattice: res^D particles on a cell-centred square/cubic lattice, spacing dx = 1 / res,
equal masses m = rho0 dx^D (rho0 = 1), h = 1.2348 dx, v = 0, IDs 1..N (x slowest).
Ambient: u0 = P0 / ((gamma - 1) rho0).
Energy injection: the total energy E is added as internal energy to the particles near the
box centre c = (0.5, ..., 0.5), weighted by the cubic spline of support radius H = radius * dx:
    w_i = W(|x_i - c| / H),  W(q) = 1 - 6 q^2 + 6 q^3 (q < 1/2),  2 (1 - q)^3 (1/2 <= q < 1),  0 beyond,
    u_i = u0 + E w_i / (m sum_j w_j),
so sum_i m_i u_i = E + u0 M exactly. With an even res the centre lies between particles
(radius 2: 32 heated particles in 3D, 12 in 2D); with an odd res one particle sits at the centre.
SWIFT's SedovBlast examples instead inject into the particles within a small radius (uniformly).
The exact solution (tools/exact/sedov.py) assumes a point explosion in a cold gas (P0 -> 0).
"""
import numpy as np

from ic_common import ETA, GAMMA, Parser, add_output, lattice, parse_gamma, positive_float, write

PROG = "make_sedov.py"


def cubic_spline(q):
    """Unnormalised cubic spline (M4) on support q in [0, 1]."""
    q = np.asarray(q, float)
    return np.where(q < 0.5, 1 - 6 * q**2 + 6 * q**3, np.where(q < 1, 2 * (1 - q) ** 3, 0.0))


def sedov_ic(dim, res, E=1.0, P0=1e-6, gamma=GAMMA, radius=2.0, rho0=1.0):
    if res < 2:
        raise ValueError(f"--res must be >= 2, got {res}")
    if not 0 < radius * 1.0 / res <= 0.25:
        raise ValueError(f"--radius {radius} spacings must be > 0 and at most a quarter of the box")
    dx = 1.0 / res
    pos = lattice([res] * dim, dx)
    n = len(pos)
    m = rho0 * dx**dim
    r = np.linalg.norm(pos[:, :dim] - 0.5, axis=1)
    w = cubic_spline(r / (radius * dx))
    if w.sum() <= 0:
        raise ValueError(f"no particle within {radius} spacings of the centre")
    u0 = P0 / ((gamma - 1) * rho0)
    u = u0 + E * w / (m * w.sum())
    return pos, np.zeros_like(pos), np.full(n, m), np.full(n, ETA * dx), u, int((w > 0).sum())


def main():
    ap = Parser(__doc__, prog=PROG)
    ap.add_argument("--dim", type=int, choices=(2, 3), required=True)
    ap.add_argument("--res", type=int, required=True, help="lattice points per unit length (N = res^D)")
    ap.add_argument("--E", type=positive_float, default=1.0, help="blast energy (default 1)")
    ap.add_argument("--P0", type=positive_float, default=1e-6, help="ambient pressure (default 1e-6)")
    ap.add_argument("--radius", type=positive_float, default=2.0,
                    help="injection kernel support in lattice spacings (default 2)")
    ap.add_argument("--gamma", type=parse_gamma, default=GAMMA, help="adiabatic index (default 5/3)")
    add_output(ap)
    a = ap.parse_args()
    try:
        pos, vel, m, h, u, heated = sedov_ic(a.dim, a.res, a.E, a.P0, a.gamma, a.radius)
    except ValueError as e:
        ap.error(str(e))
    write(PROG, a.output, pos, vel, m, h, u, 1.0, a.dim)
    print(f"E = {a.E:g} in {heated} particles")


if __name__ == "__main__":
    main()
