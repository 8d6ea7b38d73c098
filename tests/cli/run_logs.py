#!/usr/bin/python3
"""timesteps.txt and statistics.txt beside the snapshots, end to end on the built-in Sod tube.

usage: run_logs.py SPHTASK_BIN

One run to t = 0.05 (-t 2, --default-res 8), then the same run in two parts (--steps 5 with a
checkpoint, then --restart to t = 0.05). Asserts:
  - timesteps.txt: one row per step (the summary's count), steps numbered 1..N, times increasing
    to t_end, and the updates adding up to the "work:" line's particle updates, exactly;
  - statistics.txt: a row at t = 0 and at t_end, and in between one at the first step on or after
    each hundredth of the run (the default Statistics:delta_time), found from timesteps.txt; the
    last row's E/E0 - 1 is the "conservation:" line's figure (printed to 4 digits); the mass is
    constant to round-off (the sum's order changes with re-sorts);
  - Statistics:delta_time=0.01 gives rows at the first steps on or after 0.01, 0.02, ...;
  - the run in two parts appends to both files (one header each) and its rows are the uninterrupted
    run's, but for the wall-clock column (restarts are bitwise reproducible);
  - tools/plot_statistics.py draws the statistics and prints the same final energy error.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
T_END = 0.05
PROBLEMS = []


def check(ok, message):
    if not ok:
        PROBLEMS.append(message)


def sphtask(binary, *args):
    res = subprocess.run([binary] + list(args), capture_output=True, text=True, timeout=budget.seconds(60))
    if res.returncode != 0:
        sys.exit(f"run_logs.py: sphtask {' '.join(args)} failed ({res.returncode}): {res.stderr.strip()}")
    return res.stdout


def rows(path):
    with open(path) as f:
        text = f.read()
    headers = sum(1 for block in re.split(r"\n(?=[^#])", text) if block.startswith("#"))
    return np.loadtxt(path, comments="#", ndmin=2), headers


def check_schedule(label, stats, steps, dt):
    """Rows at t = 0, at the first step on or after each k dt, and at t_end (and nowhere else)."""
    times = steps[:, 1]
    wanted = {0.0, float(times[-1])}
    k = 1
    while k * dt < T_END:
        due = times[times >= k * dt]
        if len(due):
            wanted.add(float(due[0]))
        k += 1
    got = [float(t) for t in stats[:, 1]]
    check(got == sorted(wanted), f"{label}: statistics rows at {len(got)} times, wanted {len(wanted)} "
                                 f"(first differences: {sorted(set(got) ^ wanted)[:4]})")


def main():
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_run_logs_")
    try:
        base = ["--default-res", "8", "-t", "2", "--t-end", str(T_END)]
        full = os.path.join(tmp, "full")
        out = sphtask(binary, *base, "-o", full)
        n_steps = int(re.search(r"^done: (\d+) steps", out, re.M).group(1))
        updates = int(re.search(r"^work: (\d+) particle updates", out, re.M).group(1))
        dE_printed = float(re.search(r"^conservation: E/E0 - 1 = (\S+),", out, re.M).group(1))

        steps, step_headers = rows(os.path.join(full, "timesteps.txt"))
        stats, stat_headers = rows(os.path.join(full, "statistics.txt"))
        check(step_headers == 1 and stat_headers == 1, f"headers: {step_headers} and {stat_headers}, wanted 1 each")
        check(len(steps) == n_steps and np.array_equal(steps[:, 0], np.arange(1, n_steps + 1)),
              f"timesteps.txt: {len(steps)} rows numbered {steps[0, 0]:.0f}..{steps[-1, 0]:.0f}, the run took {n_steps}")
        check(np.all(np.diff(steps[:, 1]) > 0) and abs(steps[-1, 1] - T_END) <= 1e-12,
              f"timesteps.txt: times not increasing to {T_END} (last {steps[-1, 1]})")
        check(int(steps[:, 5].sum()) == updates, f"timesteps.txt: {int(steps[:, 5].sum())} updates, work: {updates}")

        check(stats[0, 0] == 0 and stats[0, 1] == 0 and stats[-1, 1] == steps[-1, 1],
              "statistics.txt: no row at the start or at the end")
        check_schedule("default delta_time", stats, steps, T_END / 100)
        dE = stats[-1, 5] / stats[0, 5] - 1
        # 4 significant digits printed: agreement to half a unit in the 4th digit.
        check(abs(dE - dE_printed) <= 5e-4 * abs(dE_printed) + 1e-15,
              f"statistics.txt: final E/E0 - 1 = {dE:.6e}, conservation line {dE_printed:.3e}")
        check(np.all(np.abs(stats[:, 9] / stats[0, 9] - 1) < 1e-12), "statistics.txt: the mass changes")
        check(np.allclose(stats[:, 5], stats[:, 3] + stats[:, 4], rtol=1e-15, atol=0),
              "statistics.txt: total != kinetic + thermal")

        sched = os.path.join(tmp, "sched")
        sphtask(binary, *base, "-P", "Statistics:delta_time=0.01", "-o", sched)
        s2, _ = rows(os.path.join(sched, "statistics.txt"))
        t2, _ = rows(os.path.join(sched, "timesteps.txt"))
        check_schedule("Statistics:delta_time=0.01", s2, t2, 0.01)

        parts = os.path.join(tmp, "parts")
        sphtask(binary, *base, "--steps", "5", "-P", "Restarts:delta_time=1", "-o", parts)
        sphtask(binary, "--restart", os.path.join(parts, "restart"), "--t-end", str(T_END), "-t", "2")
        p_steps, p_step_headers = rows(os.path.join(parts, "timesteps.txt"))
        p_stats, p_stat_headers = rows(os.path.join(parts, "statistics.txt"))
        check(p_step_headers == 1 and p_stat_headers == 1,
              f"continued run: headers {p_step_headers} and {p_stat_headers}, wanted 1 each (appended)")
        wall = [6]  # the wall-clock column of timesteps.txt; statistics' is the last
        same_steps = p_steps.shape == steps.shape and np.array_equal(np.delete(p_steps, wall, 1), np.delete(steps, wall, 1))
        check(same_steps, f"continued run: timesteps.txt differs from the uninterrupted run's ({len(p_steps)} rows)")
        # The continued part starts its own schedule at the checkpoint, so compare the rows both have.
        common = np.intersect1d(stats[:, 1], p_stats[:, 1])
        a = stats[np.isin(stats[:, 1], common)][:, :10]
        b = p_stats[np.isin(p_stats[:, 1], common)][:, :10]
        check(len(common) >= 2 and a.shape == b.shape and np.array_equal(a, b),
              f"continued run: statistics rows at the same times differ ({len(common)} shared times)")

        png = os.path.join(tmp, "statistics.png")
        res = subprocess.run(["/usr/bin/python3", os.path.join(TOOLS, "plot_statistics.py"),
                              os.path.join(full, "statistics.txt"), "-o", png], capture_output=True, text=True,
                             timeout=budget.seconds(120))
        m = re.search(r"E/E0 - 1 = (\S+) at", res.stdout)
        check(res.returncode == 0 and os.path.getsize(png) > 0 and m and float(m.group(1)) == float(f"{dE:.3e}"),
              f"plot_statistics.py: exit {res.returncode}: {(res.stdout + res.stderr).strip()[-300:]}")
        print(f"run_logs.py: {n_steps} steps, {updates} updates, {len(stats)} statistics rows, final E/E0 - 1 "
              f"{dE:.3e}; continued run identical")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if PROBLEMS:
        sys.exit("run_logs.py: FAIL:\n  " + "\n  ".join(PROBLEMS))


if __name__ == "__main__":
    main()
