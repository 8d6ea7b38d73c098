#!/usr/bin/python3
"""Individual time steps on a Sedov blast (3D, res 24, P0 = 1e-6, t = 0.05, CFL 0.05), end to end.

usage: time_bins.py SPHTASK_BIN

Three runs of tools/scenes/sedov_3d.yml: individual time steps with the limiter (the default),
one shared step (--global-dt), and individual steps without the limiter
(TimeIntegration:max_bin_difference=-1). Asserts:
  - with the limiter: total energy within 2e-3 of the initial, the shock front within 5% of the
    exact radius, and fewer than half the particle updates of the shared step;
  - the limiter matters: without it the energy error is more than ten times larger, and the
    front is farther from the exact radius.
Why CFL 0.05: the energy error is the integration's and falls with the step. Measured at res 24
with CFL 0.1 (not asserted): limiter 1.2e-3 (2.0e-3 before inactive particles' h and rho were
predicted with the grad-h factor), shared step 0.83e-3, no limiter +9.2% and the front 5.9% beyond
the exact radius; at CFL 0.05 see the printed figures.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
sys.path.insert(0, TOOLS)
import score  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402


def run(binary, ic, out, extra):
    cmd = [binary, os.path.join(TOOLS, "scenes", "sedov_3d.yml"), "-P", f"InitialConditions:file_name={ic}",
           "-P", "SPH:CFL_condition=0.05", "-t", "2", "-o", out] + extra
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=budget.seconds(300))
    if res.returncode != 0:
        sys.exit(f"time_bins.py: {' '.join(cmd)} failed: {res.stderr.strip()}")
    steps, updates = 0, 0
    done = re.search(r"done: (\d+) steps .* ([0-9.e+]+) particle-updates/s", res.stdout)
    seconds = re.search(r"\(([0-9.]+) s in steps\)", res.stdout)
    steps = int(done.group(1))
    updates = float(done.group(2)) * float(seconds.group(1))
    snaps = sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))
    s = score.score_sedov(score.read_snapshot(os.path.join(out, snaps[-1])))
    return steps, updates, s


def main():
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_time_bins_")
    try:
        ic = os.path.join(tmp, "sedov.hdf5")
        subprocess.run([os.path.join(TOOLS, "ics", "make_sedov.py"), "--dim", "3", "--res", "24", "-o", ic],
                       check=True, capture_output=True)
        rows = {}
        for name, extra in [("limiter", []), ("shared", ["--global-dt"]),
                            ("no limiter", ["-P", "TimeIntegration:max_bin_difference=-1"])]:
            rows[name] = run(binary, ic, os.path.join(tmp, name.replace(" ", "_")), extra)
        n = 24 ** 3
        print(f"{'run':<11} {'steps':>6} {'updates/(N steps)':>18} {'E/E0-1':>10} {'front/R':>8}")
        for name, (steps, updates, s) in rows.items():
            print(f"{name:<11} {steps:6d} {updates / (n * steps):18.3f} {s['E_ratio'] - 1:10.2e} "
                  f"{s['R_front_ratio']:8.4f}")
        failures = []
        lim, shared, off = rows["limiter"], rows["shared"], rows["no limiter"]
        if abs(lim[2]["E_ratio"] - 1) > 2e-3:
            failures.append("energy with the limiter")
        if abs(lim[2]["R_front_ratio"] - 1) > 0.05:
            failures.append("shock front with the limiter")
        if lim[1] > 0.5 * shared[1]:
            failures.append("individual steps did not save half the updates")
        if abs(off[2]["E_ratio"] - 1) < 10 * abs(lim[2]["E_ratio"] - 1):
            failures.append("no-limiter energy error not ten times larger")
        if abs(off[2]["R_front_ratio"] - 1) <= abs(lim[2]["R_front_ratio"] - 1):
            failures.append("no-limiter front not farther off")
        if failures:
            sys.exit("time_bins.py: FAILED: " + "; ".join(failures))
        print("time_bins.py: OK")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
