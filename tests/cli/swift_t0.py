#!/usr/bin/python3
"""sphtask's t = 0 state of SWIFT's 3D Sod IC agrees with SWIFT's own t = 0 snapshot.

usage: swift_t0.py SPHTASK_BIN [DATA]

Runs `sphtask -i DATA/sod3d_n160_ic.hdf5 --steps 0 -o TMP -q` and compares TMP/snapshot_0000.hdf5
with SWIFT's own t = 0 snapshot of that IC, DATA/swift_sod3d_n160_0000.hdf5 (DATA: default
tests/data/swift-sod3d), particle by particle (matched by ParticleIDs): Densities, SmoothingLengths, Pressures and InternalEnergies
must agree to 1e-4 relative for EVERY particle (SWIFT's README: "about 1e-4"; SWIFT stores them
as float32, so ~1e-7 is the floor; measured 2.2e-6 / 4.0e-7 / 3.8e-6 / 1.9e-6 max). Coordinates must
be equal. Entropies are reported, not asserted. (Velocities are not compared: SWIFT's t = 0
snapshot holds velocities extrapolated by its first half kick, not the IC's zeros.)
"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

TOL = 1e-4
ASSERTED = ("Densities", "SmoothingLengths", "Pressures", "InternalEnergies")
REPORTED = ("Entropies",)


def read(path):
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        ids = g["ParticleIDs"][:].astype(np.int64)
        order = np.argsort(ids, kind="stable")
        d = {k: g[k][:].astype(np.float64)[order] for k in ASSERTED + REPORTED + ("Coordinates",)}
        d["ids"] = ids[order]
        d["t"] = float(np.ravel(f["Header"].attrs["Time"])[0])
    return d


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: swift_t0.py SPHTASK_BIN [DATA]")
    here = os.path.dirname(os.path.abspath(__file__))
    binary = os.path.abspath(sys.argv[1])
    data = sys.argv[2] if len(sys.argv) == 3 else os.path.join(here, "..", "data", "swift-sod3d")
    ic = os.path.join(data, "sod3d_n160_ic.hdf5")
    ref = os.path.join(data, "swift_sod3d_n160_0000.hdf5")
    tmp = tempfile.mkdtemp(prefix="sphtask_swift_t0_")
    try:
        r = subprocess.run([binary, "-i", ic, "--steps", "0", "-o", os.path.join(tmp, "out"), "-q"],
                           capture_output=True, text=True, timeout=budget.seconds(60))
        snap = os.path.join(tmp, "out", "snapshot_0000.hdf5")
        if r.returncode != 0 or not os.path.isfile(snap):
            print(f"swift_t0.py: FAIL: sphtask exit {r.returncode}: {r.stderr.strip()}")
            return 1
        a, b = read(snap), read(ref)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    problems = []
    if not np.array_equal(a["ids"], b["ids"]):
        print(f"swift_t0.py: FAIL: the ParticleIDs differ ({len(a['ids'])} vs SWIFT's {len(b['ids'])})")
        return 1
    if a["t"] != 0.0 or b["t"] != 0.0:
        problems.append(f"Header/Time {a['t']} (sphtask), {b['t']} (SWIFT): expected 0")
    if not np.array_equal(a["Coordinates"], b["Coordinates"]):
        problems.append("Coordinates differ from SWIFT's at t = 0")

    n = len(a["ids"])
    print(f"{n} particles matched by ParticleIDs; relative difference sphtask vs SWIFT at t = 0:")
    print(f"{'field':<17} {'max':>10} {'median':>10}  worst ID   {'sphtask':>12} {'SWIFT':>12}")
    for k in ASSERTED + REPORTED:
        rel = np.abs(a[k] - b[k]) / np.abs(b[k])
        i = int(np.argmax(rel))
        print(f"{k:<17} {rel[i]:10.3e} {np.median(rel):10.3e}  {a['ids'][i]:8d}  {a[k][i]:12.6g} {b[k][i]:12.6g}"
              + ("" if k in ASSERTED else "  (not asserted)"))
        if k in ASSERTED:
            bad = np.flatnonzero(~(rel <= TOL))  # NaN counts as bad
            if len(bad):
                problems.append(f"{k}: {len(bad)} particles differ by more than {TOL:g} relative "
                                f"(worst ID {a['ids'][i]}: {rel[i]:.3e})")
    if problems:
        print("swift_t0.py: FAIL:\n  " + "\n  ".join(problems))
        return 1
    print(f"swift_t0.py: OK: all {n} particles within {TOL:g} of SWIFT in {', '.join(ASSERTED)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
