#!/usr/bin/python3
"""Kelvin-Helmholtz instability ICs (2D) in a periodic unit box, SWIFT type-3 HDF5, as in SWIFT's
HydroTests/KelvinHelmholtz_2D (sharp interfaces, equal masses, seeded mode of McNally et al. 2012).

Strip 0.25 < y < 0.75: rho1 = 2, v_x = +0.5; outside: rho2 = 1, v_x = -0.5; P = 2.5 everywhere.
Dense strip: square lattice, res points per unit length (res even), spacing dx1 = 1/res, rows at
  y = 0.25 + (j + 0.5) dx1. Mass m = rho1 dx1^2 for every particle.
Outer band (0.75 < y < 1.25, wrapped): nx2 columns (spacing 1/nx2) and ny2 rows (spacing 0.5/ny2),
  rows at y = 0.75 + (j + 0.5) 0.5/ny2 (mod 1), nx2 in {floor, ceil}(res/sqrt 2) and
  ny2 = round(res^2 / (4 nx2)) chosen to make m nx2 (2 ny2) closest to 1. The spacing ratio is then
  ~sqrt 2 (exactly only for special res), so rho2 is within ~1-3% of 1: the generator prints it,
  and u is set from each region's actual lattice density so that P = 2.5 holds exactly.
h = 1.2348 x local spacing (sqrt of the cell area in the outer band).
Seed: v_y = amp sin(4 pi x) [exp(-(y - 0.25)^2 / (2 s^2)) + exp(-(y - 0.75)^2 / (2 s^2))],
  s = 0.05 / sqrt 2 (SWIFT's profile; SWIFT uses amp = 0.1, default here 0.01).
Order: dense strip then outer band, x slowest; IDs 1..N.
Linear growth rate of the sharp-interface mode k = 4 pi: sigma = k dv sqrt(rho1 rho2) / (rho1 + rho2)
  = 4 pi sqrt 2 / 3 = 5.92 (dv = 1).
"""
import numpy as np

from ic_common import ETA, GAMMA, Parser, add_output, lattice, parse_gamma, write

PROG = "make_kh.py"
RHO1, RHO2, V1, V2, P = 2.0, 1.0, 0.5, -0.5, 2.5
SEED_WIDTH = 0.05 / np.sqrt(2)


def outer_lattice(res):
    """(nx2, ny2) for the outer band, see the module docstring."""
    m = RHO1 / res**2
    best = None
    for nx2 in {int(np.floor(res / np.sqrt(2))), int(np.ceil(res / np.sqrt(2)))}:
        ny2 = max(1, int(round(res**2 / (4 * nx2))))
        err = abs(m * nx2 * 2 * ny2 - RHO2)
        if best is None or err < best[0]:
            best = (err, nx2, ny2)
    return best[1], best[2]


def kh_ic(res, amp=0.01, gamma=GAMMA):
    if res < 4 or res % 2:
        raise ValueError(f"--res must be an even integer >= 4, got {res}")
    dx1 = 1.0 / res
    m = RHO1 * dx1**2
    p1 = lattice([res, res // 2], dx1, origin=[0.0, 0.25])
    nx2, ny2 = outer_lattice(res)
    dx2, dy2 = 1.0 / nx2, 0.5 / ny2
    p2 = lattice([nx2, ny2], [dx2, dy2], origin=[0.0, 0.75])
    p2[:, 1] %= 1.0
    rho2 = m / (dx2 * dy2)
    pos = np.vstack([p1, p2])
    n1, n2 = len(p1), len(p2)
    vel = np.zeros_like(pos)
    vel[:n1, 0], vel[n1:, 0] = V1, V2
    x, y = pos[:, 0], pos[:, 1]
    g = np.exp(-((y - 0.25) ** 2) / (2 * SEED_WIDTH**2)) + np.exp(-((y - 0.75) ** 2) / (2 * SEED_WIDTH**2))
    vel[:, 1] = amp * np.sin(4 * np.pi * x) * g
    h = np.concatenate([np.full(n1, ETA * dx1), np.full(n2, ETA * np.sqrt(dx2 * dy2))])
    u = np.concatenate([np.full(n1, P / ((gamma - 1) * RHO1)), np.full(n2, P / ((gamma - 1) * rho2))])
    return pos, vel, np.full(n1 + n2, m), h, u, (nx2, ny2, rho2)


def main():
    ap = Parser(__doc__, prog=PROG)
    ap.add_argument("--res", type=int, required=True,
                    help="lattice points per unit length in the dense strip (even; N ~ res^2 / 2 + res^2 / 4)")
    ap.add_argument("--amp", type=float, default=0.01, help="seed amplitude of v_y (default 0.01)")
    ap.add_argument("--gamma", type=parse_gamma, default=GAMMA, help="adiabatic index (default 5/3)")
    add_output(ap)
    a = ap.parse_args()
    if not np.isfinite(a.amp) or abs(a.amp) >= 1:
        ap.error(f"--amp must be finite with |amp| < 1, got {a.amp}")
    try:
        pos, vel, m, h, u, (nx2, ny2, rho2) = kh_ic(a.res, a.amp, a.gamma)
    except ValueError as e:
        ap.error(str(e))
    write(PROG, a.output, pos, vel, m, h, u, 1.0, 2)
    print(f"dense strip {a.res} x {a.res // 2} (rho 2), outer band {nx2} x {ny2} (rho {rho2:.5f})")


if __name__ == "__main__":
    main()
