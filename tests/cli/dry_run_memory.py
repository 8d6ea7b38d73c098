#!/usr/bin/python3
"""--dry-run's predicted memory against the peak resident memory of the run it predicts.

usage: dry_run_memory.py SPHTASK_BIN

The built-in Sod tube (18,432 particles) and a 16^3 random periodic box with re-sorts: the dry run
prints "predicted memory: X MiB peak resident", the run prints its peak ("memory: peak Y MiB", the
kernel's VmHWM of the sphtask process: wait4's ru_maxrss would also count this Python process,
which the child held until its exec). Asserts the prediction is within 20% of the peak, the
accuracy the README promises.
Sanitizer builds are skipped (exit 77): their shadow memory is not the run's.
"""
import os
import re
import subprocess
import sys
import shutil
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402


def peak_mib(args):
    """Runs sphtask; the peak resident memory its summary reports, in MiB."""
    out = subprocess.run(args, capture_output=True, text=True, timeout=budget.seconds(60))
    m = re.search(r"^memory: peak ([0-9.]+) MiB", out.stdout, re.M)
    if out.returncode != 0 or not m:
        sys.exit(f"dry_run_memory.py: no peak memory from {' '.join(args)}:\n{out.stdout}{out.stderr}")
    return float(m.group(1))


def predicted_mib(args):
    out = subprocess.run(args + ["--dry-run"], capture_output=True, text=True, timeout=budget.seconds(60))
    m = re.search(r"predicted memory: ([0-9.]+) MiB peak resident", out.stdout)
    if out.returncode != 0 or not m:
        sys.exit(f"dry_run_memory.py: no prediction from {' '.join(args)} --dry-run:\n{out.stdout}{out.stderr}")
    return float(m.group(1))


def random_box(path, n=16, seed=3):
    """A periodic box of n^3 particles at random positions with random velocities (SWIFT's IC layout)."""
    rng = np.random.default_rng(seed)
    count = n ** 3
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        h.attrs["BoxSize"] = np.array([1.0, 1.0, 1.0])
        h.attrs["Dimension"] = 3
        h.attrs["NumPart_Total"] = np.array([count, 0, 0, 0, 0, 0], dtype=np.uint32)
        h.attrs["NumPart_Total_HighWord"] = np.zeros(6, dtype=np.uint32)
        h.attrs["NumPart_ThisFile"] = np.array([count, 0, 0, 0, 0, 0], dtype=np.uint32)
        h.attrs["Flag_Entropy_ICs"] = 0
        g = f.create_group("PartType0")
        g["Coordinates"] = rng.random((count, 3))
        g["Velocities"] = rng.normal(0, 0.1, (count, 3))
        g["Masses"] = np.full(count, 1.0 / count)
        g["InternalEnergy"] = np.full(count, 1.0)
        g["SmoothingLength"] = np.full(count, 1.2348 / n)
        g["ParticleIDs"] = np.arange(1, count + 1, dtype=np.int64)


def main():
    if os.environ.get("SPHTASK_SANITIZER"):
        print("skipped: a sanitizer build's resident memory is mostly shadow memory")
        sys.exit(77)
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_dry_run_memory_")
    problems = []
    try:
        box = os.path.join(tmp, "box.hdf5")
        random_box(box)
        for label, args in [("built-in Sod tube, res 16, to t = 0.1",
                             [binary, "--default-res", "16", "--t-end", "0.1", "-t", "2"]),
                            ("random 16^3 box, 20 steps", [binary, "-i", box, "--steps", "20", "-t", "2"])]:
            predicted = predicted_mib(args + ["-o", os.path.join(tmp, "dry")])
            peak = peak_mib(args + ["-o", os.path.join(tmp, "run")])
            ratio = predicted / peak
            print(f"{label}: predicted {predicted:.1f} MiB, peak {peak:.1f} MiB (ratio {ratio:.3f})")
            if not 0.8 <= ratio <= 1.2:
                problems.append(f"{label}: predicted {predicted:.1f} MiB for a peak of {peak:.1f} MiB")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if problems:
        for p in problems:
            print("FAIL:", p)
        sys.exit(1)


if __name__ == "__main__":
    main()
