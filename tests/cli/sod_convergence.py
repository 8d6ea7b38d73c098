#!/usr/bin/python3
"""Sod shock tubes at t = 0.1 in 1D and 3D at two resolutions: L1 errors below bounds, falling with N.

usage: sod_convergence.py SPHTASK_BIN [SCHEME]

SCHEME (SPH:scheme, default gadget2): the same runs and bounds for another registered scheme
(density_energy measures within 1% of gadget2 on these tubes: 1D res 64 0.002986, res 128 0.001510;
3D res 8 0.02601, res 12 0.02537).

For each (dim, res): tools/ics/make_sod.py --dim DIM --res RES, then
`sphtask -i IC --t-end 0.1 -t 2 -q -o OUT`, and tools/score_sod.py --json on the final snapshot
(default window 0.25 <= x <= 0.75, which excludes the waves of the periodic image). Asserts
  - L1_rho, L1_P, L1_v each below its bound (about 1.25 x the value measured when the test was
    written, so a real regression fails);
  - per dimension, L1_rho and L1_P at the higher resolution < at the lower one.
Prints a table (dim, res, N, L1 rho, L1 P, L1 v, wall seconds).

SWIFT's Gadget-2 figures for reference: 1D 576 particles L1_rho 0.0028; 3D 18k particles 0.0255.
Note on 3D: at these resolutions L1_rho is nearly flat in N (measured at t = 0.1: res 8 0.02583,
res 10 0.02514, res 12 0.02525, res 16 (18432 particles) 0.02552, the last matching SWIFT's 0.0255),
so the 3D "falls with resolution" check (res 8 -> 12) has only a ~2% margin. It is stable because
the results are bitwise identical for any thread count; L1_P falls monotonically (0.0353, 0.0335,
0.0327, 0.0321).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "..", "tools")
MAKE_SOD = os.path.join(TOOLS, "ics", "make_sod.py")
SCORE = os.path.join(TOOLS, "score_sod.py")
T_END = 0.1

# (dim, res): expected N and bounds on (L1_rho, L1_P, L1_v), ~1.25 x measured (sphtask 0.1.0,
# global steps, CFL 0.1, eta 1.2348, alpha 0.8; measured values in the comments).
RUNS = [
    (1, 64, 576, (0.0037, 0.0048, 0.0073)),    # measured 0.002947, 0.003818, 0.005866 (SWIFT: rho 0.0028)
    (1, 128, 1152, (0.0019, 0.0024, 0.0033)),  # measured 0.001492, 0.001949, 0.002665
    (3, 8, 2304, (0.0323, 0.0441, 0.0504)),    # measured 0.025830, 0.035294, 0.040297
    (3, 12, 7776, (0.0316, 0.0408, 0.0500)),   # measured 0.025246, 0.032673, 0.039963
]
KEYS = ("L1_rho", "L1_P", "L1_v")


def run(args, timeout=120):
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
            for k, b in zip(KEYS, bounds):
                if not s[k] < b:
                    problems.append(f"{dim}D res {res}: {k} = {s[k]:.6f} >= bound {b}")
    except (RuntimeError, subprocess.TimeoutExpired) as e:
        problems.append(str(e).replace(tmp, "TMP"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    print(f"{'dim':>3} {'res':>4} {'N':>6} {'L1 rho':>9} {'L1 P':>9} {'L1 v':>9} {'wall s':>7}")
    for dim, res, n, s, wall in rows:
        print(f"{dim:>3} {res:>4} {n:>6} {s['L1_rho']:9.6f} {s['L1_P']:9.6f} {s['L1_v']:9.6f} {wall:7.2f}")
    for dim in sorted({r[0] for r in rows}):
        mine = sorted((r for r in rows if r[0] == dim), key=lambda r: r[1])
        for lo, hi in zip(mine, mine[1:]):
            for k in ("L1_rho", "L1_P"):
                if not hi[3][k] < lo[3][k]:
                    problems.append(f"{dim}D: {k} does not fall with resolution: res {lo[1]} {lo[3][k]:.6f}"
                                    f" -> res {hi[1]} {hi[3][k]:.6f}")
    if len(rows) != len(RUNS) and not problems:
        problems.append("not every run was scored")
    if problems:
        print(f"sod_convergence.py ({scheme}): FAIL:\n  " + "\n  ".join(problems))
        return 1
    print(f"sod_convergence.py ({scheme}): OK: every L1 below its bound, L1_rho and L1_P fall with resolution")
    return 0


if __name__ == "__main__":
    sys.exit(main())
