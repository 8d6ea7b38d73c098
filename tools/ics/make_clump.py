#!/usr/bin/python3
"""A cold dense clump at rest in pressure equilibrium with a hot ambient gas: a periodic unit box
[0, 1]^D (D = 2 or 3), SWIFT type-3 HDF5. The hard case for a uniform cell grid: one region
--contrast times denser than the rest, so cells sized for the ambient kernel hold the whole clump.

Ambient: a cell-centred lattice of n^D sites, spacing dx = 1 / n, density 1; the sites inside the
sphere (disc) of radius R around the centre are left out. Clump: a cell-centred lattice of spacing
dx / contrast^(1/D) clipped to that sphere, density `contrast`. Equal masses m = dx^D everywhere,
h = 1.2348 x the local spacing, v = 0, P = 1 in both phases, so u is `contrast` times lower in the
clump (u = P / ((gamma - 1) rho)). IDs 1..N: the ambient particles, then the clump's.

R is chosen so the clump holds --clump-fraction of all the particles (default 0.685: with --n 32,
71k of 104k particles, the clump of the speed figures in the README), unless --radius is given.
"""
import numpy as np

from ic_common import ETA, GAMMA, Parser, add_output, lattice, parse_gamma, positive_float, write

PROG = "make_clump.py"


def clump_ic(dim, n, contrast, fraction=0.685, radius=None, gamma=GAMMA, P=1.0):
    if n < 4:
        raise ValueError(f"--n must be >= 4, got {n}")
    if contrast < 1:
        raise ValueError(f"--contrast must be >= 1, got {contrast}")
    dx = 1.0 / n
    dx_c = dx / contrast ** (1.0 / dim)
    unit_ball = np.pi if dim == 2 else 4.0 * np.pi / 3.0
    if radius is None:
        if not 0 < fraction < 1:
            raise ValueError(f"--clump-fraction must be in (0, 1), got {fraction}")
        # N_c = fraction (N_a + N_c), N_a ~ n^D - ball / dx^D, N_c ~ ball / dx_c^D
        ball = fraction * n**dim / ((1 - fraction) / dx_c**dim + fraction / dx**dim)
        radius = (ball / unit_ball) ** (1.0 / dim)
    if not 0 < radius < 0.5:
        raise ValueError(f"the clump's radius {radius:.3g} must be in (0, 0.5)")
    amb = lattice([n] * dim, dx)
    amb = amb[np.linalg.norm(amb[:, :dim] - 0.5, axis=1) >= radius]
    k = int(np.ceil(2 * radius / dx_c)) + 1
    sub = lattice([k] * dim, dx_c, origin=np.full(dim, 0.5 - 0.5 * k * dx_c))
    sub = sub[np.linalg.norm(sub[:, :dim] - 0.5, axis=1) < radius]
    pos = np.vstack([amb, sub])
    N = len(pos)
    m = np.full(N, dx**dim)
    rho = np.concatenate([np.ones(len(amb)), np.full(len(sub), float(contrast))])
    h = np.concatenate([np.full(len(amb), ETA * dx), np.full(len(sub), ETA * dx_c)])
    u = P / ((gamma - 1) * rho)
    return pos, np.zeros((N, 3)), m, h, u, len(sub), radius


def main():
    ap = Parser(__doc__, prog=PROG)
    ap.add_argument("--dim", type=int, choices=(2, 3), default=3)
    ap.add_argument("--n", type=int, required=True, help="ambient lattice sites per side")
    ap.add_argument("--contrast", type=positive_float, default=1000.0, help="clump / ambient density (1000)")
    ap.add_argument("--clump-fraction", type=float, default=0.685, help="share of the particles in the clump (0.685)")
    ap.add_argument("--radius", type=positive_float, default=None, help="clump radius instead of --clump-fraction")
    ap.add_argument("--gamma", type=parse_gamma, default=GAMMA)
    add_output(ap)
    a = ap.parse_args()
    try:
        pos, vel, m, h, u, n_clump, radius = clump_ic(a.dim, a.n, a.contrast, a.clump_fraction, a.radius, a.gamma)
    except ValueError as e:
        ap.error(str(e))
    write(PROG, a.output, pos, vel, m, h, u, [1.0, 1.0, 1.0], a.dim)
    print(f"clump: {n_clump} particles, radius {radius:.4g}, contrast {a.contrast:g}")


if __name__ == "__main__":
    main()
