#!/usr/bin/python3
"""Sod shock tubes at t = 0.1 in 1D and 3D: L1 errors against the exact Riemann solution, anchored
to SWIFT's figures for the same tubes, and their convergence in 1D.

usage: sod_convergence.py SPHTASK_BIN [SCHEME]

For each (dim, res): tools/ics/make_sod.py --dim DIM --res RES, then
`sphtask -i IC --t-end 0.1 -t 2 -q -o OUT [-P SPH:scheme=SCHEME]`, and tools/score_sod.py --json on
the final snapshot (default window 0.25 <= x <= 0.75, which excludes the waves of the periodic
image). Asserts
  - 1D res 64 (576 particles): L1_rho within 10% of SWIFT's Gadget-2 figure on the same tube, 0.0028
    (the same scheme and resolution: more than that is a regression, not noise; measured 0.00297);
  - 1D res 64 -> 128: L1_rho, L1_P and L1_v fall by at least a factor 1.6 (first order at the
    discontinuities, the order a shock-capturing scheme has there, is a factor 2; measured
    1.98, 1.96, 2.19);
  - 3D res 16 (18,432 particles): L1_rho within 10% of SWIFT's Gadget-2 figure, 0.0255 (measured 0.0255).
    In 3D L1_rho does not fall with N at these resolutions, for SWIFT either (0.0252 at 147k).
Prints a table (dim, res, N, L1 rho, L1 P, L1 v, wall seconds).

SCHEME (SPH:scheme, default gadget2): the same runs and bounds for another registered scheme
(density_energy measures within 1% of gadget2 on these tubes: 1D res 64 0.002986, res 128 0.001510).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "..", "tools")
MAKE_SOD = os.path.join(TOOLS, "ics", "make_sod.py")
SCORE = os.path.join(TOOLS, "score_sod.py")
T_END = 0.1

# (dim, res): expected N and the bound on L1_rho (None: none), each 1.1 x SWIFT's Gadget-2 figure.
SWIFT_1D_576, SWIFT_3D_18K = 0.0028, 0.0255
RUNS = [
    (1, 64, 576, 1.1 * SWIFT_1D_576),
    (1, 128, 1152, None),
    (3, 16, 18432, 1.1 * SWIFT_3D_18K),
]
CONVERGENCE_1D = 1.6  # L1(res 64) / L1(res 128) at least: first order would be 2
KEYS = ("L1_rho", "L1_P", "L1_v")


def run(args, timeout=120):
    timeout = budget.seconds(timeout)
    r = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        raise RuntimeError(f"{os.path.basename(args[1] if args[0] == sys.executable else args[0])} "
                           f"exit {r.returncode}: {(r.stderr or r.stdout).strip()[-300:]}")
    return r.stdout


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: sod_convergence.py SPHTASK_BIN [SCHEME]")
    binary = os.path.abspath(sys.argv[1])
    scheme = sys.argv[2] if len(sys.argv) == 3 else "gadget2"
    tmp = tempfile.mkdtemp(prefix="sphtask_sod_convergence_")
    rows, problems = [], []
    try:
        for dim, res, n_expected, bounds in RUNS:
            ic = os.path.join(tmp, f"sod{dim}d_{res}.hdf5")
            out = os.path.join(tmp, f"out{dim}d_{res}")
            run([sys.executable, MAKE_SOD, "--dim", str(dim), "--res", str(res), "-o", ic])
            t0 = time.perf_counter()
            run([binary, "-i", ic, "--t-end", str(T_END), "-t", "2", "-q", "-o", out, "-P", f"SPH:scheme={scheme}"])
            wall = time.perf_counter() - t0
            snaps = sorted(x for x in os.listdir(out) if x.startswith("snapshot_") and x.endswith(".hdf5"))
            s = json.loads(run([sys.executable, SCORE, "--json", os.path.join(out, snaps[-1])]))
            rows.append((dim, res, n_expected, s, wall))
            if abs(s["t"] - T_END) > 1e-12:
                problems.append(f"{dim}D res {res}: final snapshot at t = {s['t']}, expected {T_END}")
            if s["n"] != n_expected // 2:  # the window [0.25, 0.75] holds half the particles
                problems.append(f"{dim}D res {res}: {s['n']} particles scored, expected {n_expected // 2}")
            if bounds is not None and not s["L1_rho"] < bounds:
                problems.append(f"{dim}D res {res}: L1_rho = {s['L1_rho']:.6f} >= {bounds:.6f} (1.1 x SWIFT's)")
    except (RuntimeError, subprocess.TimeoutExpired) as e:
        problems.append(str(e).replace(tmp, "TMP"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    print(f"{'dim':>3} {'res':>4} {'N':>6} {'L1 rho':>9} {'L1 P':>9} {'L1 v':>9} {'wall s':>7}")
    for dim, res, n, s, wall in rows:
        print(f"{dim:>3} {res:>4} {n:>6} {s['L1_rho']:9.6f} {s['L1_P']:9.6f} {s['L1_v']:9.6f} {wall:7.2f}")
    one_d = sorted((r for r in rows if r[0] == 1), key=lambda r: r[1])
    for lo, hi in zip(one_d, one_d[1:]):
        for k in KEYS:
            if not lo[3][k] >= CONVERGENCE_1D * hi[3][k]:
                problems.append(f"1D: {k} falls by {lo[3][k] / hi[3][k]:.3f} from res {lo[1]} to res {hi[1]} "
                                f"(at least {CONVERGENCE_1D})")
    if len(rows) != len(RUNS) and not problems:
        problems.append("not every run was scored")
    if problems:
        print(f"sod_convergence.py ({scheme}): FAIL:\n  " + "\n  ".join(problems))
        return 1
    print(f"sod_convergence.py ({scheme}): OK: L1_rho within 10% of SWIFT's, first-order convergence in 1D")
    return 0


if __name__ == "__main__":
    sys.exit(main())
