#!/usr/bin/python3
"""Uniform periodic unit box (side 1 in each used dimension) on a cell-centred lattice,
written as SWIFT / Gadget type-3 HDF5 ICs. n^dim particles of equal mass rho / n^dim,
constant u = P / ((gamma - 1) rho), h = 1.2348 * spacing.

--perturb a   displaces every particle by a uniform random amount in [-a, a] x spacing per
              used axis (wrapped into the box).
--flow random Gaussian velocities, rms vrms per used component, mean subtracted
              (zero total momentum, equal masses).
--flow smooth a smooth shock-free flow (mean subtracted as well), k = 2 pi:
     1D: v_x = vrms sin(k x)                                        (standing sound wave)
     2D: v_x = vrms sin(k y),  v_y = vrms sin(k x)                  (divergence-free shear)
     3D: v_x = vrms sin(k y),  v_y = vrms sin(k z),  v_z = vrms sin(k x)
     in 2D/3D plus a small sound wave  v_x += wave * vrms * sin(k x)  (--wave, default 0.1).
     Each sine term is a steady or linear-wave solution; with vrms well below the sound
     speed (c = sqrt(gamma P / rho) = 1.29 for the defaults) it stays free of shocks for
     many sound-crossing times, so an energy-conservation test sees a smooth flow.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ic_common import ETA, parse_gamma  # noqa: E402
from swift_ic import write_ic  # noqa: E402


def make_box(dim, n, vrms=0.1, perturb=0.0, seed=1, rho=1.0, P=1.0, flow="random",
             wave=0.1, gamma=5 / 3):
    dx = 1.0 / n
    axis = (np.arange(n) + 0.5) * dx
    grids = np.meshgrid(*([axis] * dim), indexing="ij")
    N = n ** dim
    pos = np.zeros((N, 3))
    for k, g in enumerate(grids):
        pos[:, k] = g.ravel()
    rng = np.random.default_rng(seed)
    if perturb > 0:
        pos[:, :dim] += rng.uniform(-perturb, perturb, (N, dim)) * dx
        pos[:, :dim] %= 1.0
        pos[:, :dim][pos[:, :dim] >= 1.0] = 0.0  # x % 1 can round to 1.0 for tiny negative x
    vel = np.zeros((N, 3))
    if flow == "random":
        vel[:, :dim] = rng.normal(0.0, vrms, (N, dim))
    else:
        s = np.sin(2 * np.pi * pos)
        if dim == 1:
            vel[:, 0] = vrms * s[:, 0]
        else:
            vel[:, 0] = vrms * (s[:, 1] + wave * s[:, 0])
            vel[:, 1] = vrms * (s[:, 2] if dim == 3 else s[:, 0])
            if dim == 3:
                vel[:, 2] = vrms * s[:, 0]
    vel[:, :dim] -= vel[:, :dim].mean(axis=0)
    return pos, vel, np.full(N, rho / N), np.full(N, ETA * dx), np.full(N, P / ((gamma - 1) * rho))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dim", type=int, choices=(1, 2, 3), required=True)
    ap.add_argument("--n", type=int, required=True, help="particles per side")
    ap.add_argument("--vrms", type=float, default=0.1, help="velocity amplitude (default 0.1)")
    ap.add_argument("--perturb", type=float, default=0.0,
                    help="random displacement amplitude, fraction of the spacing (default 0)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rho", type=float, default=1.0)
    ap.add_argument("--P", type=float, default=1.0)
    ap.add_argument("--gamma", type=parse_gamma, default=5 / 3, help="adiabatic index for u (default 5/3)")
    ap.add_argument("--flow", choices=("random", "smooth"), default="random")
    ap.add_argument("--wave", type=float, default=0.1,
                    help="smooth flow, 2D/3D: sound-wave amplitude relative to vrms (default 0.1)")
    ap.add_argument("-o", "--output", required=True, help="output HDF5 file")
    a = ap.parse_args()
    if a.n < 1:
        ap.error("--n must be >= 1")
    if a.rho <= 0 or a.P <= 0:
        ap.error("--rho and --P must be positive")
    if a.vrms < 0 or not 0 <= a.perturb < 0.5:
        ap.error("need --vrms >= 0 and 0 <= --perturb < 0.5")
    pos, vel, m, h, u = make_box(a.dim, a.n, a.vrms, a.perturb, a.seed, a.rho, a.P, a.flow,
                                 a.wave, a.gamma)
    try:
        N = write_ic(a.output, pos, vel, m, h, u, None, [1.0, 1.0, 1.0], a.dim)
    except (ValueError, OSError) as e:
        sys.exit(f"make_box.py: error: {e}")
    print(f"{N} particles -> {a.output}")


if __name__ == "__main__":
    main()
