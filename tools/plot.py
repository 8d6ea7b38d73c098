#!/usr/bin/python3
"""Plot a snapshot of a test problem against its reference solution.

usage: plot.py SCENE SNAPSHOT... -o PNG      (SCENE: sod, sedov, noh, gresho, kh, square)

sod     density, pressure, v_x and entropy P / rho^gamma against x (particles as dots) with the
        exact solution of the periodic tube (the Sod problem at x = 0.5 for 0.25 <= x <= 0.75 and its
        reversed image at x = 0 = 1 outside; exact while the two problems' waves have not met,
        t < ~0.19 for gamma 5/3).
sedov   density, pressure, radial velocity and internal energy against r (dots, binned means)
        with the exact Sedov-Taylor profile for E (--E, default 1); dotted lines: the density
        peak and the front radius of tools/score.py sedov.
noh     the same panels with the exact Noh solution (unit inflow); the dotted line marks r_valid.
gresho  v_phi and pressure against r with the stationary profile.
kh      density map (particles coloured by density); with several snapshots also the mode
        amplitude against time with the linear growth e^(5.92 t) (the last snapshot is mapped).
square  density and pressure maps with the original square outlined.
The scene-specific figures are those of tools/score.py, which this imports.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import score  # noqa: E402
from score import gresho, noh, riemann, sedov  # noqa: E402


def dots(ax, x, y, **kw):
    ax.plot(x, y, ".", ms=1.5, color="C0", alpha=0.4, rasterized=True, label="particles", **kw)


# ---------------------------------------------------------------- sod

def sod_exact_periodic(x, t, gamma):
    """Exact (rho, P, v) on [0, 1] for the tube with contacts at 0.5 and 0 = 1."""
    SOD = score.SOD
    rev = SOD[3:] + SOD[:3]
    mid = (x >= 0.25) & (x <= 0.75)
    with np.errstate(divide="ignore", invalid="ignore"):
        if t > 0:
            xi = np.where(mid, (x - 0.5) / t, np.where(x < 0.25, x, x - 1.0) / t)
        else:
            xi = np.where(mid, np.where(x < 0.5, -np.inf, np.inf), np.where(x < 0.25, np.inf, -np.inf))
    rho, u, p = riemann.sample(xi, *SOD, gamma)
    r2, u2, p2 = riemann.sample(xi, *rev, gamma)
    return np.where(mid, rho, r2), np.where(mid, p, p2), np.where(mid, u, u2)


def plot_sod(s, gamma=5 / 3):
    x = s["x"][:, 0]
    A = s.get("A", s["P"] / s["rho"] ** gamma)
    xe = np.linspace(0.0, s["box"][0], 4001)
    re, pe, ve = sod_exact_periodic(xe, s["t"], gamma)
    panels = [("density", s["rho"], re), ("pressure", s["P"], pe),
              ("velocity $v_x$", s["v"][:, 0], ve), ("entropy $P/\\rho^\\gamma$", A, pe / re ** gamma)]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, (name, q, qe) in zip(axes.flat, panels):
        ax.plot(x, q, ".", ms=1, color="C0", alpha=0.5, rasterized=True, label="particles")
        ax.plot(xe, qe, "-", lw=1, color="k", label="exact")
        ax.set_ylabel(name)
    for ax in axes[1]:
        ax.set_xlabel("x")
    axes[0, 0].legend(loc="best", markerscale=8)
    fig.suptitle(f"Sod shock tube: t = {s['t']:.4g}, N = {len(x)}")
    return fig


# ---------------------------------------------------------------- radial profiles

def radial_panels(s, r_max, exact, title, marks=(), gamma=5 / 3):
    """2 x 2 panels rho, P, v_r, u against r; exact(r) -> (rho, v_r, P)."""
    d, r = score.offsets(s)
    vr = score.radial_velocity(s, d, r)
    u = s["u"] if "u" in s else s["P"] / ((gamma - 1) * s["rho"])
    re = np.linspace(1e-6 * r_max, r_max, 2000)
    rho_e, v_e, P_e = exact(re)
    panels = [("density", s["rho"], rho_e), ("pressure", s["P"], P_e),
              ("radial velocity $v_r$", vr, v_e),
              ("internal energy u", u, P_e / ((gamma - 1) * np.maximum(rho_e, 1e-300)))]
    width = score.mean_spacing(s)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    sel = r < r_max
    for ax, (name, q, qe) in zip(axes.flat, panels):
        dots(ax, r[sel], q[sel])
        rb, qb, _ = score.binned(r, q, width, r_max)
        ax.plot(rb, qb, "o", ms=3, color="C1", label="binned mean")
        if qe is not None:
            ax.plot(re, qe, "-", lw=1, color="k", label="exact")
        if name.startswith("internal") and np.all(q[sel] > 0):  # u spans decades: log scale
            ax.set_yscale("log")
            ax.set_ylim(0.5 * q[sel].min(), 2 * q[sel].max())
        for m in marks:
            ax.axvline(m, ls=":", lw=0.8, color="gray")
        ax.set_ylabel(name)
    for ax in axes[1]:
        ax.set_xlabel("r")
    axes[0, 0].legend(loc="best", markerscale=4)
    fig.suptitle(title)
    return fig


def plot_sedov(s, E=1.0, gamma=5 / 3):
    score.need_dim(s, (2, 3), "sedov")
    D = s["dim"]
    if not s["t"] > 0:
        raise ValueError("sedov needs t > 0")
    rho0 = float(s["m"].sum() / np.prod(s["box"][:D])) if "m" in s else 1.0
    sd = sedov.Sedov(D, gamma)
    R = sd.shock_radius(s["t"], E, rho0)
    r_max = min(1.5 * R, 0.5 * s["box"][:D].min())
    title = f"Sedov-Taylor {D}D: t = {s['t']:.4g}, N = {len(s['rho'])}, R_shock = {R:.4f} (xi0 = {sd.xi0:.4f})"
    try:  # dotted lines: density peak and front radius (score.py refuses snapshots too late for the box)
        sc = score.score_sedov(s, E=E, gamma=gamma)
        title += f"; dotted: peak {sc['R_shock_ratio']:.3f} R, front {sc['R_front_ratio']:.3f} R"
        marks = [sc["R_shock"], sc["R_front"]]
    except ValueError:
        marks = []
    return radial_panels(s, r_max, lambda r: sd.sample(r, s["t"], E, rho0, 1e-6), title, marks=marks, gamma=gamma)


def plot_noh(s, gamma=5 / 3):
    score.need_dim(s, (2, 3), "noh")
    D, t = s["dim"], s["t"]
    L = float(s["box"][:D].min())
    r_valid = min(0.45 * L, 0.5 * L - t)
    return radial_panels(s, 0.5 * L, lambda r: noh.sample(r, t, D, gamma, P0=1e-6),
                         f"Noh {D}D: t = {t:.4g}, N = {len(s['rho'])}, r_shock = {noh.shock_radius(t, gamma):.4f}",
                         marks=[r_valid] if r_valid > 0 else [], gamma=gamma)


def plot_gresho(s):
    score.need_dim(s, (2,), "gresho")
    d, r = score.offsets(s, gresho.CENTRE)
    v = s["v"]
    with np.errstate(invalid="ignore", divide="ignore"):
        vphi = np.where(r > 0, (d[:, 0] * v[:, 1] - d[:, 1] * v[:, 0]) / r, 0.0)
    re = np.linspace(0.0, 0.7, 1401)
    ve, Pe = gresho.profile(re)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, q, qe, name in ((axes[0], vphi, ve, "$v_\\phi$"), (axes[1], s["P"], Pe, "pressure")):
        dots(ax, r, q)
        rb, qb, _ = score.binned(r, q, 0.02, 0.7)
        ax.plot(rb, qb, "o", ms=3, color="C1", label="binned mean")
        ax.plot(re, qe, "-", lw=1, color="k", label="exact")
        ax.set_xlabel("r")
        ax.set_ylabel(name)
    axes[0].legend(loc="best", markerscale=4)
    fig.suptitle(f"Gresho-Chan vortex: t = {s['t']:.4g}, N = {len(r)}")
    return fig


# ---------------------------------------------------------------- maps

def density_map(ax, s, q=None, label="density", cmap="viridis"):
    q = s["rho"] if q is None else q
    x = s["x"][:, :2] % s["box"][:2]
    # marker area (points^2) ~ the particle's area m / rho on an axis ~3.3 inches wide
    area = s["m"] / s["rho"] if "m" in s else np.prod(s["box"][:2]) / len(q)
    size = np.maximum(0.3, (72 * 3.3) ** 2 * area / np.prod(s["box"][:2]))
    sc = ax.scatter(x[:, 0], x[:, 1], c=q, s=size, marker="s", lw=0, cmap=cmap, rasterized=True)
    ax.set_xlim(0, s["box"][0])
    ax.set_ylim(0, s["box"][1])
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.figure.colorbar(sc, ax=ax, label=label, shrink=0.85)


def plot_kh(snaps):
    snaps = sorted(snaps, key=lambda s: s["t"])
    for s in snaps:
        score.need_dim(s, (2,), "kh")
    s = snaps[-1]
    if len(snaps) == 1:
        fig, ax = plt.subplots(figsize=(6.5, 5.5))
        density_map(ax, s)
        ax.set_title(f"Kelvin-Helmholtz: t = {s['t']:.4g}, N = {len(s['rho'])}")
        return fig
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5.2))
    density_map(ax, s)
    ax.set_title(f"t = {s['t']:.4g}, N = {len(s['rho'])}")
    t = np.array([q["t"] for q in snaps])
    M = np.array([score.kh_amplitude(q) for q in snaps])
    ax2.semilogy(t, M, "o-", ms=3, label="mode amplitude M")
    k = int(np.argmin(np.abs(t - 0.1)))
    ax2.semilogy(t, M[k] * np.exp(score.KH_SIGMA * (t - t[k])), "k--", lw=1,
                 label=f"linear theory, $\\sigma$ = {score.KH_SIGMA:.2f}")
    ax2.set_xlabel("t")
    ax2.set_ylabel("M")
    ax2.legend(loc="best")
    fig.suptitle("Kelvin-Helmholtz")
    return fig


def plot_square(s):
    score.need_dim(s, (2,), "square")
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    density_map(axes[0], s)
    density_map(axes[1], s, s["P"], "pressure", "coolwarm")
    for ax in axes:
        ax.plot([0.25, 0.75, 0.75, 0.25, 0.25], [0.25, 0.25, 0.75, 0.75, 0.25], "w-", lw=0.7)
    fig.suptitle(f"Square test: t = {s['t']:.4g}, N = {len(s['rho'])}")
    return fig


def figure(scene, snaps, gamma=5 / 3, E=1.0):
    """The figure of a scene for its snapshots (several only for kh)."""
    s = snaps[0]
    if scene == "sedov":
        score.need(s, "m", "u")
    return {"sod": lambda: plot_sod(s, gamma), "sedov": lambda: plot_sedov(s, E, gamma),
            "noh": lambda: plot_noh(s, gamma), "gresho": lambda: plot_gresho(s),
            "kh": lambda: plot_kh(snaps), "square": lambda: plot_square(s)}[scene]()


def main():
    ap = score.Parser(prog="plot.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", choices=score.SCENES)
    ap.add_argument("snapshot", nargs="+", help="snapshot file(s); several only for kh")
    ap.add_argument("-o", "--output", required=True, help="output PNG")
    ap.add_argument("--gamma", type=score.parse_gamma, default=None,
                    help="adiabatic index (default: the snapshot's own, /HydroScheme, else 5/3)")
    ap.add_argument("--E", type=float, default=1.0, help="sedov: blast energy (default 1)")
    a = ap.parse_args()
    if a.scene != "kh" and len(a.snapshot) != 1:
        ap.error(f"{a.scene} takes one snapshot, got {len(a.snapshot)}")
    try:
        snaps = [score.read_snapshot(p) for p in a.snapshot]
        fig = figure(a.scene, snaps, score.snapshot_gamma(snaps[-1], a.gamma), a.E)
        fig.tight_layout()
        fig.savefig(a.output, dpi=120)
    except (ValueError, RuntimeError, OSError) as e:
        sys.exit(f"plot.py {a.scene}: error: {e}")
    print(a.output)


if __name__ == "__main__":
    main()
