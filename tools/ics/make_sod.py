#!/usr/bin/python3
"""Sod shock tube ICs in a periodic box [0, 1] (x), SWIFT / Gadget type-3 HDF5.

Left  (x < 0.5):  rho = 1,     P = 1
Right (x >= 0.5): rho = 0.125, P = 0.1,  v = 0, u = P / ((gamma - 1) rho).
Through periodicity a second, reversed contact sits at x = 0 = 1.

Lattices (points at cell centres (i + 0.5) * spacing inside each half):
  3D: box 1 x 1/8 x 1/8, dense cubic lattice dx = (1/8)/R, sparse 2 dx, equal masses
      (R = 20 reproduces the shared SWIFT IC, 36000 particles).
  2D: box 1 x 1/8, dense square lattice dx = (1/8)/R, sparse 2 dx; the sparse mass is HALF the
      dense one (number-density ratio 4 x mass ratio 2 = density ratio 8).
  1D: box 1, R particles in the sparse half, 8 R in the dense half, equal masses.
Unused BoxSize components are 1. h = 1.2348 * local spacing ( = eta (m/rho)^(1/d) ).
Order: dense half then sparse half, each with x slowest and z fastest; IDs 1..N.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ic_common import ETA, parse_gamma  # noqa: E402
from swift_ic import write_ic  # noqa: E402

RHO_L, P_L, RHO_R, P_R = 1.0, 1.0, 0.125, 0.1


def lattice(x0, counts, spacing):
    """Cell-centred lattice starting at (x0, 0, 0); counts per axis; x slowest."""
    axes = [(np.arange(c) + 0.5) * spacing for c in counts]
    axes[0] = axes[0] + x0
    grids = np.meshgrid(*axes, indexing="ij")
    pos = np.zeros((grids[0].size, 3))
    for k, g in enumerate(grids):
        pos[:, k] = g.ravel()
    return pos


def sod_ic(dim, res, gamma):
    """Return dict of arrays and box for the Sod tube with resolution res."""
    if dim in (2, 3):
        if res < 2 or res % 2:
            raise ValueError(f"--res must be an even integer >= 2 for dim {dim}, got {res}")
        dx = 0.125 / res
        nd = [4 * res] + [res] * (dim - 1)          # dense half: 0.5 / dx = 4 R along x
        ns = [2 * res] + [res // 2] * (dim - 1)     # sparse half: spacing 2 dx
        box = [1.0, 0.125, 0.125 if dim == 3 else 1.0]
        m_dense = RHO_L * dx ** dim
        m_sparse = m_dense if dim == 3 else m_dense / 2
        ratio = 2                                    # sparse spacing / dense spacing
    else:
        if res < 1:
            raise ValueError(f"--res must be >= 1, got {res}")
        nd, ns = [8 * res], [res]
        dx = 0.5 / (8 * res)
        box = [1.0, 1.0, 1.0]
        m_dense = m_sparse = RHO_L * dx
        ratio = 8
    pd = lattice(0.0, nd, dx)
    ps = lattice(0.5, ns, ratio * dx)
    nL, nR = len(pd), len(ps)
    pos = np.vstack([pd, ps])
    uL = P_L / ((gamma - 1) * RHO_L)
    uR = P_R / ((gamma - 1) * RHO_R)
    return dict(pos=pos, vel=np.zeros_like(pos),
                mass=np.concatenate([np.full(nL, m_dense), np.full(nR, m_sparse)]),
                h=np.concatenate([np.full(nL, ETA * dx), np.full(nR, ETA * ratio * dx)]),
                u=np.concatenate([np.full(nL, uL), np.full(nR, uR)]),
                ids=np.arange(1, nL + nR + 1, dtype=np.uint64), box=box, dim=dim)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dim", type=int, choices=(1, 2, 3), required=True)
    ap.add_argument("--res", type=int, required=True,
                    help="3D/2D: particles across the 1/8 width on the dense side (even); "
                         "1D: particles in the sparse half")
    ap.add_argument("--gamma", type=parse_gamma, default=5 / 3, help="adiabatic index (default 5/3)")
    ap.add_argument("-o", "--output", required=True, help="output HDF5 file")
    a = ap.parse_args()
    try:
        ic = sod_ic(a.dim, a.res, a.gamma)
        n = write_ic(a.output, ic["pos"], ic["vel"], ic["mass"], ic["h"], ic["u"], ic["ids"],
                     ic["box"], ic["dim"])
    except (ValueError, OSError) as e:
        sys.exit(f"make_sod.py: error: {e}")
    print(f"{n} particles -> {a.output}")


if __name__ == "__main__":
    main()
