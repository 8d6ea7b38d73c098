#!/usr/bin/python3
"""Exact Riemann solver for the ideal-gas Euler equations (Toro 2009, ch. 4).

  solve(rhoL, uL, pL, rhoR, uR, pR, gamma) -> (p_star, u_star)
      Newton-Raphson on the pressure function f(p) = f_L(p) + f_R(p) + (uR - uL),
      started from Toro's adaptive guess (PVRS / two-rarefaction / two-shock).
  sample(xi, rhoL, uL, pL, rhoR, uR, pR, gamma) -> (rho, u, p)
      the self-similar solution at xi = (x - x0) / t (numpy array; +-inf gives the
      initial states, i.e. t = 0).
  star_states(...) -> dict with p*, u*, rho*_L, rho*_R and the wave speeds.

Running this file checks it against Toro's Table 4.3 and conservation of the sampled
solution, and prints the Sod values for gamma 1.4 and 5/3.
"""
import sys

import numpy as np


def _sound(rho, p, gamma):
    return np.sqrt(gamma * p / rho)


def _f_and_df(p, rhoK, pK, cK, gamma):
    """Toro (4.6)-(4.7), (4.37): pressure function of one side and its derivative."""
    if p > pK:  # shock
        A = 2.0 / ((gamma + 1.0) * rhoK)
        B = (gamma - 1.0) / (gamma + 1.0) * pK
        q = np.sqrt(A / (p + B))
        return (p - pK) * q, q * (1.0 - 0.5 * (p - pK) / (B + p))
    pr = p / pK  # rarefaction
    f = 2.0 * cK / (gamma - 1.0) * (pr ** ((gamma - 1.0) / (2.0 * gamma)) - 1.0)
    return f, pr ** (-(gamma + 1.0) / (2.0 * gamma)) / (rhoK * cK)


def _guess(rhoL, uL, pL, cL, rhoR, uR, pR, cR, gamma):
    """Toro's adaptive initial guess (section 9.5.2)."""
    g1 = (gamma - 1.0) / (2.0 * gamma)
    ppv = max(0.0, 0.5 * (pL + pR) - 0.125 * (uR - uL) * (rhoL + rhoR) * (cL + cR))
    pmin, pmax = min(pL, pR), max(pL, pR)
    if pmax / pmin <= 2.0 and pmin <= ppv <= pmax:
        return ppv
    if ppv < pmin:  # two-rarefaction approximation
        pq = (pL / pR) ** g1
        um = (pq * uL / cL + uR / cR + 2.0 / (gamma - 1.0) * (pq - 1.0)) / (pq / cL + 1.0 / cR)
        ptl = 1.0 + 0.5 * (gamma - 1.0) * (uL - um) / cL
        ptr = 1.0 + 0.5 * (gamma - 1.0) * (um - uR) / cR
        return 0.5 * (pL * ptl ** (1.0 / g1) + pR * ptr ** (1.0 / g1))
    # two-shock approximation
    a = 2.0 / (gamma + 1.0)
    b = (gamma - 1.0) / (gamma + 1.0)
    geL = np.sqrt(a / rhoL / (b * pL + ppv))
    geR = np.sqrt(a / rhoR / (b * pR + ppv))
    return (geL * pL + geR * pR - (uR - uL)) / (geL + geR)


def solve(rhoL, uL, pL, rhoR, uR, pR, gamma, tol=1e-14, max_iter=100):
    """Return (p_star, u_star). Raises ValueError for bad input or vacuum generation."""
    rhoL, uL, pL, rhoR, uR, pR, gamma = map(float, (rhoL, uL, pL, rhoR, uR, pR, gamma))
    if min(rhoL, pL, rhoR, pR) <= 0 or gamma <= 1:
        raise ValueError("densities and pressures must be positive and gamma > 1")
    cL, cR = _sound(rhoL, pL, gamma), _sound(rhoR, pR, gamma)
    if 2.0 / (gamma - 1.0) * (cL + cR) <= uR - uL:
        raise ValueError("the initial data generate a vacuum (pressure positivity condition)")
    p = max(_guess(rhoL, uL, pL, cL, rhoR, uR, pR, cR, gamma), 1e-12 * min(pL, pR))
    for _ in range(max_iter):
        fL, dL = _f_and_df(p, rhoL, pL, cL, gamma)
        fR, dR = _f_and_df(p, rhoR, pR, cR, gamma)
        p_new = p - (fL + fR + uR - uL) / (dL + dR)
        if p_new <= 0:
            p_new = 0.5 * p
        change = 2.0 * abs(p_new - p) / (p_new + p)
        p = p_new
        if change < tol:
            break
    else:
        raise RuntimeError("Newton iteration for p* did not converge")
    fL, _ = _f_and_df(p, rhoL, pL, cL, gamma)
    fR, _ = _f_and_df(p, rhoR, pR, cR, gamma)
    return p, 0.5 * (uL + uR) + 0.5 * (fR - fL)


def star_states(rhoL, uL, pL, rhoR, uR, pR, gamma):
    """p*, u*, rho*L, rho*R and the wave speeds (head/tail of fans, or shock speeds)."""
    ps, us = solve(rhoL, uL, pL, rhoR, uR, pR, gamma)
    b = (gamma - 1.0) / (gamma + 1.0)
    g1 = (gamma - 1.0) / (2.0 * gamma)
    g2 = (gamma + 1.0) / (2.0 * gamma)
    cL, cR = _sound(rhoL, pL, gamma), _sound(rhoR, pR, gamma)
    out = dict(p_star=ps, u_star=us)
    if ps > pL:
        out["rho_starL"] = rhoL * (ps / pL + b) / (b * ps / pL + 1.0)
        out["left_shock_speed"] = uL - cL * np.sqrt(g2 * ps / pL + g1)
    else:
        out["rho_starL"] = rhoL * (ps / pL) ** (1.0 / gamma)
        out["left_fan_head"] = uL - cL
        out["left_fan_tail"] = us - cL * (ps / pL) ** g1
    if ps > pR:
        out["rho_starR"] = rhoR * (ps / pR + b) / (b * ps / pR + 1.0)
        out["right_shock_speed"] = uR + cR * np.sqrt(g2 * ps / pR + g1)
    else:
        out["rho_starR"] = rhoR * (ps / pR) ** (1.0 / gamma)
        out["right_fan_head"] = uR + cR
        out["right_fan_tail"] = us + cR * (ps / pR) ** g1
    return out


def sample(xi, rhoL, uL, pL, rhoR, uR, pR, gamma):
    """(rho, u, p) arrays of the exact solution at xi = (x - x0) / t (Toro section 4.5)."""
    xi = np.asarray(xi, dtype=np.float64)
    s = star_states(rhoL, uL, pL, rhoR, uR, pR, gamma)
    ps, us = s["p_star"], s["u_star"]
    g3 = 2.0 * gamma / (gamma - 1.0)
    a, b = 2.0 / (gamma + 1.0), 0.5 * (gamma - 1.0)
    cL, cR = _sound(rhoL, pL, gamma), _sound(rhoR, pR, gamma)
    rho = np.empty_like(xi)
    u = np.empty_like(xi)
    p = np.empty_like(xi)

    def put(mask, r, v, q):
        rho[mask], u[mask], p[mask] = r, v, q

    left = xi <= us
    # left of the contact
    if "left_shock_speed" in s:
        unshocked = left & (xi <= s["left_shock_speed"])
        put(unshocked, rhoL, uL, pL)
        put(left & ~unshocked, s["rho_starL"], us, ps)
    else:
        put(left & (xi <= s["left_fan_head"]), rhoL, uL, pL)
        put(left & (xi > s["left_fan_tail"]), s["rho_starL"], us, ps)
        fan = left & (xi > s["left_fan_head"]) & (xi <= s["left_fan_tail"])
        c = a * (cL + b * (uL - xi[fan]))
        put(fan, rhoL * (c / cL) ** (2.0 / (gamma - 1.0)), a * (cL + b * uL + xi[fan]),
            pL * (c / cL) ** g3)
    right = ~left
    if "right_shock_speed" in s:
        unshocked = right & (xi >= s["right_shock_speed"])
        put(unshocked, rhoR, uR, pR)
        put(right & ~unshocked, s["rho_starR"], us, ps)
    else:
        put(right & (xi >= s["right_fan_head"]), rhoR, uR, pR)
        put(right & (xi < s["right_fan_tail"]), s["rho_starR"], us, ps)
        fan = right & (xi < s["right_fan_head"]) & (xi >= s["right_fan_tail"])
        c = a * (cR - b * (uR - xi[fan]))
        put(fan, rhoR * (c / cR) ** (2.0 / (gamma - 1.0)), a * (-cR + b * uR + xi[fan]),
            pR * (c / cR) ** g3)
    return rho, u, p


# Toro 2009, Tables 4.1 and 4.3 (gamma = 1.4): state, then p*, u*, rho*L, rho*R
TORO_TESTS = [
    ((1.0, 0.0, 1.0, 0.125, 0.0, 0.1), (0.30313, 0.92745, 0.42632, 0.26557)),
    ((1.0, -2.0, 0.4, 1.0, 2.0, 0.4), (0.00189, 0.00000, 0.02185, 0.02185)),
    ((1.0, 0.0, 1000.0, 1.0, 0.0, 0.01), (460.894, 19.5975, 0.57506, 5.99924)),
    ((1.0, 0.0, 0.01, 1.0, 0.0, 100.0), (46.0950, -6.19633, 5.99242, 0.57511)),
    ((5.99924, 19.5975, 460.894, 5.99242, -6.19633, 46.0950), (1691.64, 8.68975, 14.2823, 31.0426)),
]


def _self_check():
    ok = True
    for k, (state, ref) in enumerate(TORO_TESTS, 1):
        s = star_states(*state, 1.4)
        got = (s["p_star"], s["u_star"], s["rho_starL"], s["rho_starR"])
        # Toro quotes 5-6 significant digits
        good = all(abs(g - r) <= 6e-5 * max(abs(r), 1.0) for g, r in zip(got, ref))
        ok &= good
        print(f"{'OK  ' if good else 'FAIL'} Toro test {k}: p*={got[0]:.6g} u*={got[1]:.6g} "
              f"rho*L={got[2]:.6g} rho*R={got[3]:.6g}  (Toro {ref})")
    # conservation of the sampled Sod solution at t = 1 on [-X, X] (walls far from the waves):
    # mass and energy constant, momentum grows by (pL - pR) t
    for gamma in (1.4, 5.0 / 3.0):
        X, n = 3.0, 600001
        xi = np.linspace(-X, X, n)
        rho, u, p = sample(xi, 1.0, 0.0, 1.0, 0.125, 0.0, 0.1, gamma)
        E = p / (gamma - 1.0) + 0.5 * rho * u * u
        mass, mom, ener = (np.trapz(q, xi) for q in (rho, rho * u, E))
        exp = (X * 1.125, 0.9, X * (1.0 + 0.1) / (gamma - 1.0))
        err = max(abs(g - e) / e for g, e in zip((mass, mom, ener), exp))
        good = err < 1e-4
        ok &= good
        print(f"{'OK  ' if good else 'FAIL'} conservation of sampled Sod, gamma={gamma:.4g}: "
              f"max rel error {err:.1e}")
    for name, gamma in (("1.4", 1.4), ("5/3", 5.0 / 3.0)):
        s = star_states(1.0, 0.0, 1.0, 0.125, 0.0, 0.1, gamma)
        print(f"Sod gamma={name}: " + ", ".join(f"{k}={v:.6f}" for k, v in s.items()))
    return ok


def main():
    import argparse
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--state", nargs=6, type=float, metavar=("rhoL", "uL", "pL", "rhoR", "uR", "pR"),
                    help="print the star state of this problem instead of running the self-check")
    ap.add_argument("--gamma", type=float, default=1.4, help="adiabatic index for --state (default 1.4)")
    a = ap.parse_args()
    if a.state is None:
        sys.exit(0 if _self_check() else 1)
    try:
        s = star_states(*a.state, a.gamma)
    except ValueError as e:
        sys.exit(f"riemann.py: error: {e}")
    print(", ".join(f"{k}={v:.6g}" for k, v in s.items()))


if __name__ == "__main__":
    main()
