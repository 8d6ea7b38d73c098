#!/usr/bin/python3
"""Noh (1987) implosion: cold gas (rho0, P -> 0) streaming radially inwards at speed v0 in
D = 1 (planar), 2 (cylindrical) or 3 (spherical) dimensions. An outgoing shock at
    r_s = v0 t (gamma - 1) / 2
separates
    r < r_s: rho = rho0 ((gamma+1)/(gamma-1))^D, v = 0, P = rho0 v0^2 (gamma-1)/2 ((gamma+1)/(gamma-1))^D
    r > r_s: rho = rho0 (1 + v0 t / r)^(D-1),    v_r = -v0, P = P0 (rho/rho0)^gamma (P0 = 0: cold)
For gamma 5/3: post-shock rho = 4, 16, 64 and P = 4/3, 16/3, 64/3 in 1D, 2D, 3D.
In a periodic box of side L centred on the implosion the solution holds at r while r + v0 t < L/2
(the gas there has come from inside the box's inscribed sphere), i.e. everywhere inside the shock
while t < L / ((gamma + 1) v0).
Running this file checks mass conservation of the sampled solution.
"""
import sys

import numpy as np


def shock_radius(t, gamma=5.0 / 3.0, v0=1.0):
    return v0 * t * (gamma - 1.0) / 2.0


def post_shock(dim, gamma=5.0 / 3.0, rho0=1.0, v0=1.0):
    """(rho, P) inside the shock."""
    c = ((gamma + 1.0) / (gamma - 1.0)) ** dim
    return rho0 * c, rho0 * v0 * v0 * 0.5 * (gamma - 1.0) * c


def sample(r, t, dim, gamma=5.0 / 3.0, rho0=1.0, v0=1.0, P0=0.0):
    """(rho, v_r, P) at radii r (array) and time t >= 0."""
    if dim not in (1, 2, 3):
        raise ValueError(f"dim must be 1, 2 or 3, got {dim}")
    r = np.asarray(r, float)
    rs = shock_radius(t, gamma, v0)
    rho2, P2 = post_shock(dim, gamma, rho0, v0)
    with np.errstate(divide="ignore", invalid="ignore"):
        rho1 = rho0 * (1.0 + v0 * t / np.where(r > 0, r, np.inf)) ** (dim - 1)
    inside = r < rs
    rho = np.where(inside, rho2, rho1)
    v = np.where(inside, 0.0, -v0)
    P = np.where(inside, P2, P0 * (rho1 / rho0) ** gamma)
    return rho, v, P


def _self_check():
    ok = True
    t, X = 0.6, 1.0
    for dim in (1, 2, 3):
        # mass inside radius X at time t equals the initial mass inside X + v0 t
        edges = np.linspace(0.0, X, 400001)
        r = 0.5 * (edges[1:] + edges[:-1])
        rho, v, P = sample(r, t, dim)
        mass = np.sum(rho * np.diff(edges**dim))
        exact = (X + t) ** dim
        good = abs(mass / exact - 1) < 1e-4
        ok &= good
        rho2, P2 = post_shock(dim)
        print(f"{'OK  ' if good else 'FAIL'} D={dim}: mass(r<{X}) / initial mass(r<{X + t}) = {mass / exact:.7f};"
              f" gamma 5/3: r_s = {shock_radius(t):.4f}, rho2 = {rho2:g}, P2 = {P2:.6g}")
    return ok


if __name__ == "__main__":
    import argparse
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    sys.exit(0 if _self_check() else 1)
