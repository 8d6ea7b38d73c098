#!/usr/bin/python3
"""Check make_sod.py --dim 3 --res 20 against the shared SWIFT Sod IC.

Compares N, BoxSize, Dimension and, after sorting both files by position (x, y, z),
Coordinates, Masses, InternalEnergy, SmoothingLength and Velocities to a relative 1e-12;
also reports whether the particle order and IDs agree as written. Exit 0 when all match.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

SHARED = "/work/shared/data/swift-sod3d/sod3d_n160_ic.hdf5"
HERE = os.path.dirname(os.path.abspath(__file__))


def load(path):
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        d = {k: g[k][:] for k in ("Coordinates", "Velocities", "Masses", "SmoothingLength",
                                  "InternalEnergy", "ParticleIDs")}
        d["BoxSize"] = np.broadcast_to(f["Header"].attrs["BoxSize"], (3,))
        d["Dimension"] = int(f["Header"].attrs.get("Dimension", 3))
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--shared", default=SHARED, help="SWIFT IC (default: %(default)s)")
    ap.add_argument("--ours", help="our IC file (default: generate one with make_sod.py)")
    a = ap.parse_args()
    if not os.path.exists(a.shared):
        sys.exit(f"check_against_swift.py: error: {a.shared} not found")
    with tempfile.TemporaryDirectory() as tmp:
        ours = a.ours
        if ours is None:
            ours = os.path.join(tmp, "sod3d_r20.hdf5")
            subprocess.run([os.path.join(HERE, "make_sod.py"), "--dim", "3", "--res", "20",
                            "-o", ours], check=True, stdout=subprocess.DEVNULL)
        A, B = load(ours), load(a.shared)
    ok = True

    def report(name, good, detail=""):
        nonlocal ok
        ok &= bool(good)
        print(f"{'OK  ' if good else 'FAIL'} {name} {detail}")

    nA, nB = len(A["Masses"]), len(B["Masses"])
    report("N", nA == nB, f"ours {nA} swift {nB}")
    report("BoxSize", np.allclose(A["BoxSize"], B["BoxSize"], rtol=1e-12, atol=0),
           f"ours {list(A['BoxSize'])} swift {list(B['BoxSize'])}")
    report("Dimension", A["Dimension"] == B["Dimension"])
    if nA != nB:
        sys.exit(1)
    same_order = np.array_equal(A["Coordinates"], B["Coordinates"])
    print(f"info same particle order as written: {same_order}; "
          f"same IDs per position: {same_order and np.array_equal(A['ParticleIDs'], B['ParticleIDs'])}")
    for D in (A, B):
        c = D["Coordinates"]
        order = np.lexsort((c[:, 2], c[:, 1], c[:, 0]))
        for k in ("Coordinates", "Velocities", "Masses", "SmoothingLength", "InternalEnergy"):
            D[k] = D[k][order]
    for k in ("Coordinates", "Masses", "InternalEnergy", "SmoothingLength", "Velocities"):
        diff = np.abs(A[k] - B[k])
        scale = np.maximum(np.abs(B[k]), 1e-300)
        rel = np.max(diff / scale) if np.any(B[k] != 0) else np.max(diff)
        report(k, rel <= 1e-12, f"max rel diff {rel:.3e}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
