#!/usr/bin/python3
"""Gresho-Chan vortex (Gresho & Chan 1990; Liska & Wendroff 2003): a stationary solution of the
Euler equations with rho = 1, centred at (0.5, 0.5):
    v_phi(r) = 5 r (r < 0.2),  2 - 5 r (0.2 <= r < 0.4),  0 (r >= 0.4)
    P(r)     = 5 + 12.5 r^2 (r < 0.2),  9 + 12.5 r^2 - 20 r + 4 ln(5 r) (0.2 <= r < 0.4),
               3 + 4 ln 2 (r >= 0.4)
dP/dr = rho v_phi^2 / r holds in each ring and P is continuous. The peak v_phi = 1 is at r = 0.2.
Running this file checks the radial balance and continuity.
"""
import sys

import numpy as np

RHO = 1.0
CENTRE = (0.5, 0.5)
R_PEAK, V_PEAK = 0.2, 1.0


def profile(r):
    """(v_phi, P) at radii r (array)."""
    r = np.asarray(r, float)
    inner, ring = r < 0.2, (r >= 0.2) & (r < 0.4)
    vphi = np.where(inner, 5 * r, np.where(ring, 2 - 5 * r, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        ring_p = 9 + 12.5 * r**2 - 20 * r + 4 * np.log(np.where(ring, 5 * r, 1.0))
    P = np.where(inner, 5 + 12.5 * r**2, np.where(ring, ring_p, 3 + 4 * np.log(2.0)))
    return vphi, P


def _self_check():
    r, dr = np.linspace(1e-3, 0.6, 6001), 1e-6
    vphi, _ = profile(r)
    dPdr = (profile(r + dr)[1] - profile(r - dr)[1]) / (2 * dr)
    smooth = (np.abs(r - 0.2) > 2 * dr) & (np.abs(r - 0.4) > 2 * dr)
    err = np.max(np.abs(dPdr - RHO * vphi**2 / r)[smooth])
    jumps = [abs(np.diff(profile(np.array([x - 1e-12, x + 1e-12]))[1])[0]) for x in (0.2, 0.4)]
    ok = err < 1e-5 and max(jumps) < 1e-9
    print(f"{'OK  ' if ok else 'FAIL'} radial balance max |dP/dr - v^2/r| = {err:.1e}, "
          f"pressure jumps at 0.2, 0.4: {jumps[0]:.1e}, {jumps[1]:.1e}")
    return ok


if __name__ == "__main__":
    import argparse
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    sys.exit(0 if _self_check() else 1)
