#!/usr/bin/python3
"""A full disk: the run stops with exit 4 and one message, leaves no temporary file, and keeps the
files written before it (snapshots, checkpoints) intact.

usage: full_disk.py SPHTASK_BIN

Mounts a small tmpfs (needs root: exit 77, a skip, without it), fills it to a few hundred KiB of
free space, and runs the built-in tube into it: the first snapshot fits, a later one or a
checkpoint does not. Then a SIGTERM checkpoint on the full disk.
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402
from checks import wait_for_first_snapshot  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: full_disk.py SPHTASK_BIN")
    binary = os.path.abspath(sys.argv[1])
    mnt = tempfile.mkdtemp(prefix="sphtask_full_disk_")
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1200k", "tmpfs", mnt], capture_output=True).returncode != 0:
        print("full_disk.py: SKIP: cannot mount a small tmpfs here (needs root)")
        os.rmdir(mnt)
        return 77
    problems = []
    try:
        out = os.path.join(mnt, "out")
        # snapshot_0000 (~265 KB) fits; with 1 MiB of margin asked for per file, snapshot_0001 does not
        r = subprocess.run([binary, "--default-res", "8", "--snapshot-dt", "0.02", "-q", "-o", out],
                           capture_output=True, text=True, timeout=budget.seconds(60))
        line = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
        print(f"full disk, snapshots: exit {r.returncode}: {line}")
        if r.returncode != 4 or "disk is full" not in line:
            problems.append(f"snapshots: exit {r.returncode} (expected 4), message {line!r}")
        left = sorted(os.listdir(out))
        if any(f.endswith(".tmp") for f in left):
            problems.append(f"a temporary file was left: {left}")
        if "snapshot_0000.hdf5" not in left:
            problems.append(f"the first snapshot is missing: {left}")
        # A SIGTERM checkpoint that meets the full disk.
        shutil.rmtree(out)
        p = subprocess.Popen([binary, "--default-res", "8", "--t-end", "10", "-q", "-o", out],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wait_for_first_snapshot(p, out, 5)
        with open(os.path.join(mnt, "filler"), "wb") as f:  # leave ~100 KB
            free = shutil.disk_usage(mnt).free
            f.write(b"\0" * max(free - 100 * 1024, 0))
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=budget.seconds(60))
        line = err.strip().splitlines()[-1] if err.strip() else ""
        print(f"full disk, SIGTERM checkpoint: exit {p.returncode}: {line}")
        if p.returncode != 4 or "disk is full" not in line:
            problems.append(f"SIGTERM checkpoint: exit {p.returncode} (expected 4), message {line!r}")
        restart = os.path.join(out, "restart")
        if os.path.isdir(restart) and any(f.endswith(".tmp") for f in os.listdir(restart)):
            problems.append(f"a temporary checkpoint was left: {os.listdir(restart)}")
    finally:
        subprocess.run(["umount", mnt], capture_output=True)
        os.rmdir(mnt)
    if problems:
        print("full_disk.py: FAIL:\n  " + "\n  ".join(problems))
        return 1
    print("full_disk.py: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
