"""What the CLI tests share: collecting failed checks and reporting them at the end, running a
command that must succeed (within the test's time budget, budget.py), and waiting for a run to be
under way."""
import os
import subprocess
import sys
import time

import budget

PROBLEMS = []


def check(ok, message):
    """Records message as a failure unless ok; the test goes on to its other checks."""
    if not ok:
        PROBLEMS.append(message)


def run(args, seconds=60):
    """Runs args; its stdout. A failure ends the test, naming the command and its error."""
    res = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=budget.seconds(seconds))
    if res.returncode != 0:
        sys.exit(f"{' '.join(str(a) for a in args)} failed ({res.returncode}): {res.stderr.strip()}")
    return res.stdout


def wait_for_first_snapshot(proc, out, seconds=60):
    """Waits until the run proc, writing to out, has its first snapshot, or has ended, or the budget
    is spent. From then on the run is stepping: its stop-signal handlers are installed and it holds
    its output lock. (A fixed sleep is a race: an ASan build takes 0.5-1 s just to reach main, an
    MPI run longer, and more on a loaded machine.)"""
    deadline = time.monotonic() + budget.seconds(seconds)
    while not os.path.exists(os.path.join(out, "snapshot_0000.hdf5")) and time.monotonic() < deadline:
        if proc.poll() is not None:
            return
        time.sleep(0.02)


def finish(success):
    """Exits 1 listing the failed checks, else prints success."""
    if PROBLEMS:
        for p in PROBLEMS:
            print("FAIL:", p)
        sys.exit(1)
    print(success)
