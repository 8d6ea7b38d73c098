"""What the CLI tests share: collecting failed checks and reporting them at the end, and running a
command that must succeed (within the test's time budget, budget.py)."""
import subprocess
import sys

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


def finish(success):
    """Exits 1 listing the failed checks, else prints success."""
    if PROBLEMS:
        for p in PROBLEMS:
            print("FAIL:", p)
        sys.exit(1)
    print(success)
