#!/usr/bin/python3
"""Hard test problems, end to end through the scene files: Sedov 3D, Noh 2D, square, Gresho, KH.

usage: hard_cases.py SPHTASK_BIN [iad_shocks | iad_flows | iad_kh]   (the IAD scheme's cases only, below)

Each case makes its IC with tools/ics/make_*.py, runs `sphtask tools/scenes/SCENE.yml
-P InitialConditions:file_name=IC [-P overrides] -t 2 -q -o OUT` and scores the snapshots with
tools/score.py (imported). Every case prints its measured figures; the bounds of the "about 1.25 x
measured" kind were set from the values measured when the test was written (in the comments; the
results are bitwise identical for any thread count, so they are stable on one build). "Measured"
means with the engine's default time stepping, individual time steps (TimeIntegration:
global_time_step 0, max_bin_difference 3); the figures with global steps are given where they differ.

  sedov   3D, res 32 (32,768 particles), P0 = 1e-6, t = 0.05, sedov_3d.yml as it is (CFL 0.1):
          no NaN or inf in the final snapshot, density and entropy > 0; total energy (kinetic +
          thermal, from the snapshots) within 1e-3 of the initial (hard-case issue's bound; SWIFT's
          Gadget-2 flavour makes 1.9e-3 on 64^3); the shock front radius (score.py sedov
          R_front_ratio) within 5% of the exact R_shock.
          Measured: E1/E0 - 1 = 7.2e-4 (global steps: 9.3e-4). Before a woken particle's step was
          kept one leapfrog step and sleepers were woken at half the pair's Courant step it was
          1.15e-3, and this case ran at CFL 0.05 (7.2e-4 there then).
  noh     2D, --box 2, res 32 (4,096 particles), t = 0.6, noh_2d.yml: the post-shock plateau (median
          over 0.05 < r < 0.9 r_shock) within 10% of 16; the central density (wall heating) printed.
          Measured: plateau 14.57 = 0.911 of 16 (global steps 14.60), centre 7.73; the margin to the
          10% bound is small at this resolution (res 24: 0.883, res 64 is SWIFT's 128^2).
  square  t = 1, square.yml (Gadget-2 scheme). Res 128 (7,168 particles: the outer lattice is 64 x 64,
          SWIFT's "64^2"; the same scheme's L1 P matches SWIFT's there, 0.0370, and is 0.0627 at res 64):
          L1_P_rel within 10% of SWIFT's Gadget-2 figure (0.036); a contact with runaway surface
          tension is far above. Res 64 (1,792 particles), the contact's geometry:
          f_out (dense particles outside the square) below the outermost layer's share of the dense
            particles, 4 (k - 1) / k^2 for a k x k square (k = 32: 0.121): the contact moved by less than
            one spacing (measured 0.1016);
          corner_gap (in dense spacings) below that of the inscribed circle, (sqrt 2 - 1) k / 2 (6.63):
            the square has not become a disc (measured 4.93).
  gresho  res 64 (4,096 particles), t = 1, gresho.yml: L1 v_phi within 10% of SWIFT's Gadget-2 figure
          at this resolution (0.19), with the Gadget-2 scheme and with density-energy SPH
          (SPH:scheme density_energy).
  kh      res 64 (3,083 particles): kh_modern.yml to t = 2 (snapshots every 0.05) runs, and the
          growth rate fitted over 0.1 <= t <= 0.5 is within a factor 3 of linear theory (5.92);
          kh.yml (Gadget-2 scheme) to t = 1 runs without error (its fitted rate is printed).
          Measured: modern sigma_fit 4.378 (0.739 of linear; global steps 4.377), amplitude 0.21 at
          t = 2; Gadget-2 scheme sigma_fit 1.75 (global steps 2.13; 2.49 with 2 bins and the old
          wake-ups: the fit to a mode that barely grows is noisy), amplitude 0.0015 at t = 1.
  iad     (hard_cases.py SPHTASK_BIN iad_shocks | iad_flows | iad_kh: ctests of their own,
          cli_hard_cases_iad_shocks for Sedov and Noh, _flows for the square and Gresho, _kh for KH;
          under ASan the flows took 435 s of a sanitizer test's 900-s timeout with the square at
          res 128, KH 276 s and the shocks 202 s)
          the IAD scheme (SPH:scheme iad, tools/scenes/*_iad.yml) on the same cases, with issue 14's
          bounds: no NaN and |E/E0 - 1| < 3e-3 on Sedov 3D res 32 (P0 = 1e-6) and Noh 2D res 32; the
          Noh plateau within 10% of 16; the square's L1_P_rel (res 128, SWIFT's 64^2) and Gresho's L1
          v_phi (res 64) below SWIFT-SPHENIX's (0.025, 0.111: issue 14's table); the KH growth rate at
          res 128, fitted over 0.1 <= t <= 0.5 (run to t = 0.6), within 20% of linear theory.
          Measured: Sedov E/E0 - 1 = +1.1e-3 (before the kicks' energy balance, physics/
          integrator.hpp, and with one bin: -1.2e-3), density peak at 0.967 R_shock; Noh plateau 0.911
          of 16, E/E0 - 1 = 7.8e-5; square 0.0204; Gresho 0.0483; KH 0.839 of linear.
"""
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
SCENES = os.path.join(TOOLS, "scenes")
sys.path.insert(0, TOOLS)
import score  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

THREADS = "2"
# bounds from SWIFT's figures and from the square's geometry (see the docstring)
SWIFT_SQUARE_L1_P, SWIFT_GRESHO_64 = 0.036, 0.19
GRESHO_BOUND, SQUARE_BOUND = 1.1 * SWIFT_GRESHO_64, 1.1 * SWIFT_SQUARE_L1_P
KH_SIGMA = score.KH_SIGMA


class Case:
    def __init__(self, tmp, binary):
        self.tmp, self.binary, self.problems, self.lines = tmp, binary, [], []

    def ic(self, name, generator, *args):
        path = os.path.join(self.tmp, name + ".hdf5")
        self.call([sys.executable, os.path.join(TOOLS, "ics", generator), *args, "-o", path])
        return path

    def call(self, cmd, timeout=100):
        timeout = budget.seconds(timeout)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if r.returncode != 0:
            raise RuntimeError(f"{os.path.basename(cmd[1] if cmd[0] == sys.executable else cmd[0])} exit "
                               f"{r.returncode}: {(r.stderr or r.stdout).strip()[-300:]}")
        return r.stdout

    def run(self, scene, ic, name, *overrides):
        out = os.path.join(self.tmp, name)
        cmd = [self.binary, os.path.join(SCENES, scene + ".yml"), "-P", f"InitialConditions:file_name={ic}",
               "-t", THREADS, "-q", "-o", out]
        for o in overrides:
            cmd += ["-P", o]
        t0 = time.perf_counter()
        self.call(cmd)
        wall = time.perf_counter() - t0
        files = sorted(glob.glob(os.path.join(out, "snapshot_*.hdf5")))
        if not files:
            raise RuntimeError(f"{scene}: no snapshots in {out}")
        return files, wall

    def check(self, ok, what):
        self.lines.append(f"  {'ok  ' if ok else 'FAIL'} {what}")
        if not ok:
            self.problems.append(what)


def energy(s):
    return float(np.sum(s["m"] * (0.5 * np.sum(s["v"] ** 2, axis=1) + s["u"])))


def sedov(c):
    ic = c.ic("sedov", "make_sedov.py", "--dim", "3", "--res", "32", "--P0", "1e-6")
    files, wall = c.run("sedov_3d", ic, "sedov")
    s0, s1 = score.read_snapshot(files[0]), score.read_snapshot(files[-1])
    score.need(s1, "m", "u", "A", "h")
    c.lines.append(f"sedov 3D res 32 (N {len(s1['rho'])}), t = {s1['t']:g}: {wall:.1f} s")
    bad = [k for k in ("x", "v", "rho", "P", "u", "A", "h", "m") if not np.all(np.isfinite(s1[k]))]
    c.check(not bad, f"no NaN/inf in the final snapshot{' (bad: ' + ', '.join(bad) + ')' if bad else ''}")
    c.check(s1["rho"].min() > 0, f"min density {s1['rho'].min():.4g} > 0")
    c.check(s1["A"].min() > 0, f"min entropy {s1['A'].min():.4g} > 0")
    e0, e1 = energy(s0), energy(s1)
    c.check(abs(e1 / e0 - 1) < 1e-3, f"E1/E0 - 1 = {e1 / e0 - 1:.3e} (|.| < 1e-3; E0 = {e0:.7g})")
    r = score.score_sedov(s1, P0=1e-6)
    c.check(abs(r["R_front_ratio"] - 1) < 0.05,
            f"front radius {r['R_front']:.4f} = {r['R_front_ratio']:.4f} R_shock (within 5%); "
            f"density peak at {r['R_shock_ratio']:.4f} R_shock, rho_peak {r['rho_peak_ratio']:.3f} of exact")


def noh(c):
    ic = c.ic("noh", "make_noh.py", "--dim", "2", "--res", "32", "--box", "2")
    files, wall = c.run("noh_2d", ic, "noh")
    r = score.score_noh(score.read_snapshot(files[-1]))
    c.lines.append(f"noh 2D box 2 res 32 (N {r['N']}), t = {r['t']:g}: {wall:.1f} s")
    c.check(abs(r["plateau_ratio"] - 1) < 0.10,
            f"plateau rho {r['rho_plateau']:.3f} = {r['plateau_ratio']:.4f} of {r['rho_exact']:g} (within 10%)")
    c.lines.append(f"  info central density {r['rho_centre']:.3f} = {r['centre_ratio']:.3f} of {r['rho_exact']:g} "
                   f"(wall heating); L1 rho {r['L1_rho']:.4f}")


def square(c):
    ic = c.ic("square_128", "make_square.py", "--res", "128")
    files, wall = c.run("square", ic, "square_128")
    r = score.score_square(score.read_snapshot(files[-1]))
    c.lines.append(f"square res 128 (N {r['n']}), t = {r['t']:g}, Gadget-2 scheme: {wall:.1f} s")
    c.check(r["L1_P_rel"] < SQUARE_BOUND, f"L1_P_rel = {r['L1_P_rel']:.5g} < {SQUARE_BOUND:.4g}")
    ic = c.ic("square", "make_square.py", "--res", "64")
    files, wall = c.run("square", ic, "square")
    r = score.score_square(score.read_snapshot(files[-1]))
    c.lines.append(f"square res 64 (N {r['n']}), t = {r['t']:g}, Gadget-2 scheme: {wall:.1f} s")
    k = round(r["n_dense"] ** 0.5)  # the dense square is k x k particles
    bounds = {"f_out": 4 * (k - 1) / k ** 2, "corner_gap": (2 ** 0.5 - 1) * k / 2}
    for key, b in bounds.items():
        c.check(r[key] < b, f"{key} = {r[key]:.5g} < {b:.4g}")
    c.lines.append(f"  info L1_P_rel = {r['L1_P_rel']:.5g}, L1_rho_rel = {r['L1_rho_rel']:.5g}")


def gresho(c):
    ic = c.ic("gresho", "make_gresho.py", "--res", "64")
    for scheme in ("gadget2", "density_energy"):
        files, wall = c.run("gresho", ic, "gresho_" + scheme, f"SPH:scheme={scheme}")
        r = score.score_gresho(score.read_snapshot(files[-1]))
        c.lines.append(f"gresho res 64 (N {r['N']}), t = {r['t']:g}, {scheme}: {wall:.1f} s")
        c.check(r["L1_vphi"] < GRESHO_BOUND, f"L1 v_phi = {r['L1_vphi']:.5g} < {GRESHO_BOUND:.4g} "
                                             f"(peak {r['vphi_peak']:.3f} at r = {r['r_peak']:.2f})")


def kh(c):
    ic = c.ic("kh", "make_kh.py", "--res", "64")
    files, wall = c.run("kh_modern", ic, "kh_modern")
    r = score.score_kh([score.read_snapshot(f) for f in files])
    c.lines.append(f"kh res 64 (N {r['n']}) modern scheme to t = {r['t']:g} ({len(files)} snapshots): {wall:.1f} s")
    c.check(abs(r["t"] - 2.0) < 1e-9, f"reached t = {r['t']:g} (2)")
    c.check(KH_SIGMA / 3 < r["sigma_fit"] < 3 * KH_SIGMA,
            f"sigma_fit = {r['sigma_fit']:.4g} within a factor 3 of {KH_SIGMA:.3f} (ratio {r['sigma_ratio']:.3f}); "
            f"amplitude at t = 2 {r['amplitudes'][-1]:.3g}")
    files, wall = c.run("kh", ic, "kh_default", "TimeIntegration:time_end=1")
    s = score.read_snapshot(files[-1])
    finite = all(np.all(np.isfinite(s[k])) for k in ("x", "v", "rho", "P"))
    c.check(abs(s["t"] - 1.0) < 1e-9 and finite, f"kh res 64 Gadget-2 scheme to t = {s['t']:g}: ran, finite ({wall:.1f} s)")
    r = score.score_kh([score.read_snapshot(f) for f in files])
    c.lines.append(f"  info Gadget-2 scheme sigma_fit {r['sigma_fit']:.4g} (ratio {r['sigma_ratio']:.3f}), "
                   f"amplitude at t = 1 {r['amplitudes'][-1]:.3g}")


SPHENIX_SQUARE_L1_P, SPHENIX_GRESHO_64 = 0.025, 0.111  # issue 14's table (SWIFT 2026.04, this machine)


def iad_shocks(c):
    ic = c.ic("sedov_iad", "make_sedov.py", "--dim", "3", "--res", "32", "--P0", "1e-6")
    files, wall = c.run("sedov_3d_iad", ic, "sedov_iad")
    s0, s1 = score.read_snapshot(files[0]), score.read_snapshot(files[-1])
    c.lines.append(f"iad: sedov 3D res 32 (N {len(s1['rho'])}), t = {s1['t']:g}: {wall:.1f} s")
    bad = [k for k in ("x", "v", "rho", "P", "u", "h", "m") if not np.all(np.isfinite(s1[k]))]
    c.check(not bad and s1["rho"].min() > 0 and s1["u"].min() > 0, "no NaN/inf, rho > 0, u > 0")
    e0, e1 = energy(s0), energy(s1)
    c.check(abs(e1 / e0 - 1) < 3e-3, f"E1/E0 - 1 = {e1 / e0 - 1:.3e} (|.| < 3e-3)")
    r = score.score_sedov(s1, P0=1e-6)
    c.check(abs(r["R_shock_ratio"] - 1) < 0.05, f"density peak at {r['R_shock_ratio']:.4f} R_shock (within 5%); "
                                                f"front {r['R_front_ratio']:.4f} R_shock")
    ic = c.ic("noh_iad", "make_noh.py", "--dim", "2", "--res", "32", "--box", "2")
    files, wall = c.run("noh_2d_iad", ic, "noh_iad")
    s0, s1 = score.read_snapshot(files[0]), score.read_snapshot(files[-1])
    r = score.score_noh(s1)
    c.lines.append(f"iad: noh 2D box 2 res 32, t = {r['t']:g}: {wall:.1f} s")
    c.check(abs(r["plateau_ratio"] - 1) < 0.10, f"plateau rho {r['rho_plateau']:.3f} = {r['plateau_ratio']:.4f} of 16")
    c.check(abs(energy(s1) / energy(s0) - 1) < 3e-3, f"E1/E0 - 1 = {energy(s1) / energy(s0) - 1:.3e} (|.| < 3e-3)")


def iad_flows(c):
    ic = c.ic("square_iad", "make_square.py", "--res", "128")  # SWIFT's 64^2 (the outer lattice)
    files, wall = c.run("square_iad", ic, "square_iad")
    r = score.score_square(score.read_snapshot(files[-1]))
    c.check(r["L1_P_rel"] < SPHENIX_SQUARE_L1_P,
            f"iad: square res 128 L1_P_rel = {r['L1_P_rel']:.5g} < {SPHENIX_SQUARE_L1_P} ({wall:.1f} s)")
    ic = c.ic("gresho_iad", "make_gresho.py", "--res", "64")
    files, wall = c.run("gresho_iad", ic, "gresho_iad")
    r = score.score_gresho(score.read_snapshot(files[-1]))
    c.check(r["L1_vphi"] < SPHENIX_GRESHO_64,
            f"iad: gresho res 64 L1 v_phi = {r['L1_vphi']:.5g} < {SPHENIX_GRESHO_64} ({wall:.1f} s)")


def iad_kh(c):
    ic = c.ic("kh_iad", "make_kh.py", "--res", "128")
    files, wall = c.run("kh_iad", ic, "kh_iad", "TimeIntegration:time_end=0.6")
    r = score.score_kh([score.read_snapshot(f) for f in files])
    c.check(abs(r["sigma_ratio"] - 1) < 0.2, f"iad: kh res 128 sigma_fit = {r['sigma_fit']:.4g} = "
                                             f"{r['sigma_ratio']:.3f} of linear (within 20%; {wall:.1f} s)")


def main():
    modes = {"iad_shocks": (iad_shocks,), "iad_flows": (iad_flows,), "iad_kh": (iad_kh,)}
    if len(sys.argv) not in (2, 3) or (len(sys.argv) == 3 and sys.argv[2] not in modes):
        sys.exit("usage: hard_cases.py SPHTASK_BIN [iad_shocks | iad_flows | iad_kh]")
    binary = os.path.abspath(sys.argv[1])
    cases = modes[sys.argv[2]] if len(sys.argv) == 3 else (sedov, noh, square, gresho, kh)
    tmp = tempfile.mkdtemp(prefix="sphtask_hard_cases_")
    c = Case(tmp, binary)
    t0 = time.perf_counter()
    try:
        for case in cases:
            try:
                case(c)
            except (RuntimeError, ValueError, subprocess.TimeoutExpired) as e:
                c.check(False, f"{case.__name__}: {str(e).replace(tmp, 'TMP')}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("\n".join(c.lines))
    print(f"total {time.perf_counter() - t0:.1f} s")
    if c.problems:
        print("hard_cases.py: FAIL:\n  " + "\n  ".join(c.problems))
        return 1
    print("hard_cases.py: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
