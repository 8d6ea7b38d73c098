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
import shutil
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish, run  # noqa: E402


def figure_mib(args, pattern):
    """Runs sphtask; the MiB figure its output gives where pattern matches."""
    out = run(args)
    m = re.search(pattern, out, re.M)
    if not m:
        sys.exit(f"dry_run_memory.py: no '{pattern}' in the output of {' '.join(args)}:\n{out}")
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
    try:
        box = os.path.join(tmp, "box.hdf5")
        random_box(box)
        for label, args in [("built-in Sod tube, res 16, to t = 0.1",
                             [binary, "--default-res", "16", "--t-end", "0.1", "-t", "2"]),
                            ("random 16^3 box, 20 steps", [binary, "-i", box, "--steps", "20", "-t", "2"])]:
            predicted = figure_mib(args + ["--dry-run", "-o", os.path.join(tmp, "dry")],
                                   r"predicted memory: ([0-9.]+) MiB peak resident")
            peak = figure_mib(args + ["-o", os.path.join(tmp, "run")], r"^memory: peak ([0-9.]+) MiB")
            ratio = predicted / peak
            print(f"{label}: predicted {predicted:.1f} MiB, peak {peak:.1f} MiB (ratio {ratio:.3f})")
            check(0.8 <= ratio <= 1.2, f"{label}: predicted {predicted:.1f} MiB for a peak of {peak:.1f} MiB")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    finish("--dry-run: predictions within 20% of the peaks")


if __name__ == "__main__":
    main()
