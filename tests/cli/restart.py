#!/usr/bin/python3
"""Restarts through the CLI with real signals.

usage: restart.py SPHTASK_BIN

1. An uninterrupted run of the built-in Sod tube (res 20, 36,000 particles, to t = 0.08, snapshots
   every 0.02; a few seconds).
2. The same run sent SIGTERM half a second after its first snapshot: it must finish the step, write a checkpoint,
   say how to continue, and exit with code 5; `sphtask --restart DIR` (with another thread count)
   then finishes it, and every snapshot equals the uninterrupted run's bit for bit.
3. Two SIGINTs in a row, or SIGUSR1 then SIGTERM: the second ends the process at once (killed by
   that signal).
No temporary (.tmp) file is left anywhere.
"""
import glob
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402
import checks  # noqa: E402

ARGS = ["--default-res", "20", "--t-end", "0.08", "--snapshot-dt", "0.02", "-q"]


def snapshots(d):
    return sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, "snapshot_*.hdf5")))


def same(a, b):
    with h5py.File(a) as fa, h5py.File(b) as fb:
        if fa["Header"].attrs["Time"] != fb["Header"].attrs["Time"]:
            return False
        return all(np.array_equal(fa["PartType0"][k][:], fb["PartType0"][k][:])
                   for k in ("Coordinates", "Velocities", "Densities", "SmoothingLengths", "Entropies", "ParticleIDs"))


def main():
    sph = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_restart_")
    failures = []
    try:
        whole, split = os.path.join(tmp, "whole"), os.path.join(tmp, "split")
        subprocess.run([sph, *ARGS, "-o", whole, "-t", "2"], check=True, timeout=budget.seconds(300))

        # Interrupted once: a checkpoint, exit code 5, then --restart finishes the run.
        proc = subprocess.Popen([sph, *ARGS, "-o", split, "-t", "2"], stderr=subprocess.PIPE, text=True)
        checks.wait_for_first_snapshot(proc, split, 120)
        time.sleep(0.5)  # a few steps in (the Release run takes ~2 s), so a snapshot or two precede the stop
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=budget.seconds(120))
        if proc.returncode != 5:
            failures.append(f"SIGTERM: exit code {proc.returncode}, expected 5 ({err.strip()})")
        elif "--restart" not in err or len(err.strip().splitlines()) != 1:
            failures.append(f"SIGTERM: message {err!r}")
        restart_dir = os.path.join(split, "restart")
        checkpoints = glob.glob(os.path.join(restart_dir, "checkpoint_*.hdf5"))
        print(f"stopped with {len(snapshots(split))} snapshots written; checkpoints: "
              f"{[os.path.basename(c) for c in checkpoints]}")
        if not checkpoints:
            failures.append("no checkpoint after SIGTERM")
        else:
            res = subprocess.run([sph, "--restart", restart_dir, "-t", "1", "-q"], capture_output=True, text=True,
                                 timeout=budget.seconds(300))
            if res.returncode != 0:
                failures.append(f"--restart: exit code {res.returncode}: {res.stderr.strip()}")
            if snapshots(whole) != snapshots(split):
                failures.append(f"snapshots differ in name: {snapshots(whole)} vs {snapshots(split)}")
            for name in snapshots(whole):
                if name in snapshots(split) and not same(os.path.join(whole, name), os.path.join(split, name)):
                    failures.append(f"{name} differs after the restart")
            print(f"restarted run: {len(snapshots(split))} snapshots, bitwise equal to the uninterrupted run: "
                  f"{not any('differs' in f for f in failures)}")

        # Two signals, the same or not: the second is not caught. (res 28: steps of ~0.1 s, so the
        # second signal comes while the first step is finishing)
        for first, second in ((signal.SIGINT, signal.SIGINT), (signal.SIGUSR1, signal.SIGTERM)):
            pair = f"{first.name} then {second.name}"
            twice = os.path.join(tmp, "twice", first.name)
            proc = subprocess.Popen([sph, "--default-res", "28", "--t-end", "0.08", "-q", "-o", twice],
                                    stderr=subprocess.DEVNULL)
            checks.wait_for_first_snapshot(proc, twice, 120)
            proc.send_signal(first)
            time.sleep(0.01)  # two signals sent at once would arrive as one
            proc.send_signal(second)
            proc.wait(timeout=budget.seconds(60))
            if proc.returncode != -second:
                failures.append(f"{pair}: exit code {proc.returncode}, expected -{int(second)}")
            print(f"{pair}: exit code {proc.returncode}")

        leftovers = glob.glob(os.path.join(tmp, "**", "*.tmp"), recursive=True)
        # A process killed by the second signal may be killed in the middle of a write.
        leftovers = [p for p in leftovers if "/twice/" not in p]
        if leftovers:
            failures.append(f"temporary files left: {leftovers}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        sys.exit("restart.py: FAILED: " + "; ".join(failures))
    print("restart.py: OK")


if __name__ == "__main__":
    main()
