#!/usr/bin/python3
"""Sedov-Taylor point explosion in a uniform cold gas (cylindrical D = 2, spherical D = 3),
computed by integrating the similarity ODEs.

Similarity form (R(t) the shock radius, lambda = r / R, Rdot = 2 R / ((D + 2) t)):
    v = Rdot f(lambda),   rho = rho0 g(lambda),   P = rho0 Rdot^2 h(lambda).
Mass, momentum and entropy conservation give, with w = f - lambda,
    w g' + g f' = -(D - 1) g f / lambda
    w f' + h' / g = D f / 2
    w (h'/h - gamma g'/g) = D
(solved for f', g', h' and integrated in ln lambda from the strong-shock state at lambda = 1,
f = 2/(gamma+1), g = (gamma+1)/(gamma-1), h = 2/(gamma+1), inwards to lambda = 1e-9).
The blast energy E = rho0 Rdot^2 R^D S_D I with I = int_0^1 (g f^2 / 2 + h / (gamma-1)) lambda^(D-1)
dlambda and S_D = 2 pi (D = 2), 4 pi (D = 3) fixes
    R(t) = xi0 (E t^2 / rho0)^(1 / (D + 2)),   xi0 = (S_D I 4 / (D + 2)^2)^(-1 / (D + 2)).
In 2D, E is the energy per unit length of the cylinder (the energy of the 2D simulation).

    s = Sedov(D, gamma); s.xi0; s.shock_radius(t, E, rho0); s.sample(r, t, E, rho0, P0) -> rho, v, P

Running this file prints xi0 for gamma 5/3 and 1.4 (checked against Kamm & Timmes 2007:
spherical 1.4 -> alpha 0.8510, cylindrical 1.4 -> 0.9840, xi0 = alpha^(-1/(D+2)), and the
quoted 1.1517 for spherical 5/3) and checks that the energy integral of the sampled profile equals E.
"""
import sys

import numpy as np
from scipy.integrate import solve_ivp

LAMBDA_MIN = 1e-9


class Sedov:
    def __init__(self, dim, gamma=5.0 / 3.0):
        if dim not in (2, 3):
            raise ValueError(f"dim must be 2 or 3, got {dim}")
        if not gamma > 1:
            raise ValueError(f"gamma must be > 1, got {gamma}")
        self.dim, self.gamma = dim, float(gamma)
        g1 = gamma + 1.0
        self.f1, self.g1, self.h1 = 2.0 / g1, g1 / (gamma - 1.0), 2.0 / g1  # post-shock values
        y0 = [self.f1, np.log(self.g1), np.log(self.h1), 0.0]
        sol = solve_ivp(self._rhs, (0.0, np.log(LAMBDA_MIN)), y0, method="DOP853",
                        rtol=1e-12, atol=1e-14, dense_output=True)
        if not sol.success:
            raise RuntimeError(f"Sedov ODE integration failed: {sol.message}")
        self._sol = sol
        self.I = sol.y[3, -1]
        surface = 2 * np.pi if dim == 2 else 4 * np.pi
        self.xi0 = (surface * self.I * 4.0 / (dim + 2) ** 2) ** (-1.0 / (dim + 2))

    def _rhs(self, s, y):
        """d/d(ln lambda) of (f, ln g, ln h, -energy integral)."""
        lam = np.exp(s)
        f, g, h = y[0], np.exp(y[1]), np.exp(y[2])
        D, gam = self.dim, self.gamma
        w = f - lam
        c2 = gam * h / g
        fp = (D * f * w / 2 - D * h / g + c2 * (D - 1) * f / lam) / (w * w - c2)
        lgp = (-(D - 1) * f / lam - fp) / w            # g'/g
        lhp = D / w + gam * lgp                         # h'/h
        de = (0.5 * g * f * f + h / (gam - 1)) * lam ** (D - 1)
        return [lam * fp, lam * lgp, lam * lhp, -lam * de]

    def shock_radius(self, t, E=1.0, rho0=1.0):
        return self.xi0 * (E * t * t / rho0) ** (1.0 / (self.dim + 2))

    def post_shock(self, t, E=1.0, rho0=1.0):
        """(rho, v, P) just behind the shock at time t (the peak values of the profile)."""
        R = self.shock_radius(t, E, rho0)
        Rdot = 2.0 * R / ((self.dim + 2) * t)
        return rho0 * self.g1, Rdot * self.f1, rho0 * Rdot**2 * self.h1

    def shape(self, lam):
        """(f, g, h) at lambda in (0, 1]; below LAMBDA_MIN the values at LAMBDA_MIN (g -> 0 there)."""
        lam = np.clip(np.asarray(lam, float), LAMBDA_MIN, 1.0)
        y = self._sol.sol(np.log(lam))
        return y[0], np.exp(y[1]), np.exp(y[2])

    def sample(self, r, t, E=1.0, rho0=1.0, P0=0.0):
        """(rho, v_r, P) at radii r (array) and time t > 0; ambient rho0, 0, P0 outside."""
        r = np.asarray(r, float)
        if not t > 0:
            raise ValueError(f"t must be > 0, got {t}")
        R = self.shock_radius(t, E, rho0)
        Rdot = 2.0 * R / ((self.dim + 2) * t)
        f, g, h = self.shape(r / R)
        inside = r < R
        rho = np.where(inside, rho0 * g, rho0)
        v = np.where(inside, Rdot * f, 0.0)
        P = np.where(inside, np.maximum(rho0 * Rdot**2 * h, P0), P0)
        return rho, v, P


def _self_check():
    ok = True
    refs = {(3, 1.4): 0.8510 ** -0.2, (2, 1.4): 0.9840 ** -0.25, (3, 5.0 / 3.0): 1.1517}
    for dim in (2, 3):
        for gname, gamma in (("5/3", 5.0 / 3.0), ("1.4", 1.4)):
            s = Sedov(dim, gamma)
            ref = refs.get((dim, gamma))
            good = ref is None or abs(s.xi0 - ref) < 2e-4 * ref
            # energy of the sampled profile at t = 0.05, E = 1 (midpoint rule in r)
            t, E = 0.05, 1.0
            R = s.shock_radius(t, E)
            edges = np.linspace(0.0, R, 200001)
            r = 0.5 * (edges[1:] + edges[:-1])
            rho, v, P = s.sample(r, t, E)
            dV = (np.pi if dim == 2 else 4.0 / 3.0 * np.pi) * np.diff(edges**dim)
            Eint = np.sum((0.5 * rho * v * v + P / (gamma - 1)) * dV)
            mass = np.sum(rho * dV) / ((np.pi if dim == 2 else 4.0 / 3.0 * np.pi) * R**dim)
            egood = abs(Eint - E) < 1e-4 * E and abs(mass - 1) < 1e-4
            ok &= good and egood
            print(f"{'OK  ' if good and egood else 'FAIL'} D={dim} gamma={gname}: xi0 = {s.xi0:.6f}"
                  + (f" (reference {ref:.5f})" if ref else "")
                  + f", energy integral / E = {Eint / E:.7f}, swept mass / rho0 V = {mass:.7f}")
    return ok


def main():
    import argparse
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--profile", nargs=2, type=float, metavar=("DIM", "T"),
                    help="print r, rho, v, P at time T (E = rho0 = 1) instead of the self-check")
    ap.add_argument("--gamma", type=float, default=5.0 / 3.0, help="adiabatic index (default 5/3)")
    a = ap.parse_args()
    if a.profile is None:
        sys.exit(0 if _self_check() else 1)
    try:
        dim, t = int(a.profile[0]), a.profile[1]
        s = Sedov(dim, a.gamma)
        r = np.linspace(0.0, 1.2 * s.shock_radius(t), 61)
        rho, v, P = s.sample(r, t)
    except ValueError as e:
        sys.exit(f"sedov.py: error: {e}")
    print(f"# D={dim} gamma={a.gamma:g} t={t:g} xi0={s.xi0:.6f} R={s.shock_radius(t):.6f}\n# r rho v P")
    for row in zip(r, rho, v, P):
        print(" ".join(f"{q:.6e}" for q in row))


if __name__ == "__main__":
    main()
