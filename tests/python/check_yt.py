#!/usr/bin/python3
"""Check that yt reads a snapshot like h5py does.

Opens SNAPSHOT with tools/yt_snapshot.py's load() (yt.load itself in 3D, which must recognise the
file as SWIFT's), reads ("gas", "density"), ("gas", "pressure") and the ParticleIDs, matches them
by ID against /PartType0/Densities and Pressures read with h5py (relative 1e-12), and checks
ds.domain_right_edge == Header/BoxSize and ds.current_time == Header/Time.
Exit 0 and one "OK" line when all agree; exit 1 with one line naming the problem otherwise
(exit 2 for a missing or unreadable file).

What yt 4.1.4's SwiftDataset needs (found by removing items one at a time):
  /Header attrs BoxSize, Time, Dimension, NumPart_ThisFile
  /Units attrs "Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)",
                "Unit temperature in cgs (U_T)"
  /RuntimePars attr PeriodicBoundariesOn;  /Policy attr "cosmological integration"
  /Parameters, /HydroScheme, /SubgridScheme groups (may be empty)
  /PartType0 Coordinates, Masses, SmoothingLength (singular), and Density (singular) for
  ("gas", "density"); HDF5 soft links to the plural datasets are enough.
yt.load() additionally needs Header/Code == "SWIFT" as a fixed-length string. yt 4.1.4 fails
for Dimension 1 and 2 (its periodicity has only `Dimension` entries): tools/yt_snapshot.py pads
it to 3 entries, and adds ("gas", "pressure"), which yt's SPH frontends do not derive.

--selftest writes a minimal snapshot of that kind to a temporary folder and checks it.
"""
import argparse
import os
import sys
import tempfile

import h5py
import numpy as np

REQUIRED = {
    "Header": ("BoxSize", "Time", "Dimension", "NumPart_ThisFile"),
    "Units": ("Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)",
              "Unit temperature in cgs (U_T)"),
    "RuntimePars": ("PeriodicBoundariesOn",),
    "Policy": ("cosmological integration",),
    "Parameters": (), "HydroScheme": (), "SubgridScheme": (),
}
DATASETS = ("Coordinates", "Masses", "SmoothingLength", "Density", "Densities", "Pressures", "ParticleIDs")
sys.path.insert(0, os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools")))
import yt_snapshot  # noqa: E402


def fail(msg, code=1):
    print(f"check_yt.py: FAIL: {msg}")
    sys.exit(code)


def missing_items(f):
    out = []
    for g, attrs in REQUIRED.items():
        if g not in f:
            out.append(f"/{g}")
            continue
        out += [f"/{g}:{a}" for a in attrs if a not in f[g].attrs]
    out += [f"/PartType0/{d}" for d in DATASETS if f"PartType0/{d}" not in f]
    return out


def write_minimal_snapshot(path, n=300, dim=3, seed=2):
    """A SWIFT-like snapshot with exactly what yt 4.1.4 needs (plus the plural names)."""
    rng = np.random.default_rng(seed)
    box = np.array([1.0, 0.125, 0.125]) if dim == 3 else np.array([1.0, 0.125 if dim == 2 else 1.0, 1.0])
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(0, 1, (n, dim)) * box[:dim]
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header").attrs
        hd["BoxSize"], hd["Time"], hd["Dimension"] = box, 0.0625, np.int32(dim)
        hd["NumPart_ThisFile"] = np.array([n, 0, 0, 0, 0, 0], np.uint64)
        hd["Code"] = np.bytes_(b"SWIFT")  # fixed-length: what yt.load's detection needs
        un = f.create_group("Units").attrs
        for k in REQUIRED["Units"] + ("Unit current in cgs (U_I)",):
            un[k] = 1.0
        f.create_group("RuntimePars").attrs["PeriodicBoundariesOn"] = np.int32(1)
        f.create_group("Policy").attrs["cosmological integration"] = np.int32(0)
        for g in ("Parameters", "HydroScheme", "SubgridScheme"):
            f.create_group(g)
        p = f.create_group("PartType0")
        p["Coordinates"], p["Velocities"] = x, np.zeros((n, 3))
        p["Masses"] = np.full(n, 1.0 / n)
        p["ParticleIDs"] = rng.permutation(np.arange(1, n + 1, dtype=np.uint64))
        p["SmoothingLengths"] = np.full(n, 0.02)
        p["Densities"] = rng.uniform(0.1, 1.0, n)
        p["Pressures"] = rng.uniform(0.1, 1.0, n)
        p["SmoothingLength"] = h5py.SoftLink("/PartType0/SmoothingLengths")
        p["Density"] = h5py.SoftLink("/PartType0/Densities")


def check(path):
    try:
        with h5py.File(path, "r") as f:
            missing = missing_items(f)
            if missing:
                fail(f"{path} lacks what yt 4.1.4 needs: {', '.join(missing)}")
            rho_h5 = f["PartType0/Densities"][:]
            P_h5 = f["PartType0/Pressures"][:]
            ids_h5 = f["PartType0/ParticleIDs"][:].astype(np.int64)
            box = np.broadcast_to(np.asarray(f["Header"].attrs["BoxSize"], float), (3,))
            t = float(np.ravel(f["Header"].attrs["Time"])[0])
            dim = int(np.ravel(f["Header"].attrs["Dimension"])[0])
    except OSError as e:
        fail(f"cannot read {path} ({e})", 2)

    import yt
    from yt.frontends.swift.api import SwiftDataset
    yt.set_log_level(50)
    try:
        if dim == 3 and not isinstance(yt.load(path), SwiftDataset):
            fail(f"yt.load({path}) did not open it as a SWIFT snapshot")
        ds = yt_snapshot.load(path)
        ad = ds.all_data()
        rho_yt = ad[("gas", "density")].to("code_mass/code_length**3").d
        P_yt = ad[("gas", "pressure")].to("code_mass/(code_length*code_time**2)").d
        ids_yt = ad[("PartType0", "ParticleIDs")].d.astype(np.int64)
        right = ds.domain_right_edge.to("code_length").d
        t_yt = float(ds.current_time.to("code_time").d)
    except Exception as e:  # yt raises many kinds; report one line
        fail(f"yt could not read {path}: {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}")

    if len(rho_yt) != len(rho_h5):
        fail(f"yt read {len(rho_yt)} densities, the file has {len(rho_h5)}")
    a, b = np.argsort(ids_yt, kind="stable"), np.argsort(ids_h5, kind="stable")
    if not np.array_equal(ids_yt[a], ids_h5[b]):
        fail("ParticleIDs read by yt and by h5py differ")
    rel = np.max(np.abs(rho_yt[a] - rho_h5[b]) / np.maximum(np.abs(rho_h5[b]), 1e-300))
    if rel > 1e-12:
        fail(f"density differs between yt and h5py: max relative difference {rel:.3e}")
    rel_P = np.max(np.abs(P_yt[a] - P_h5[b]) / np.maximum(np.abs(P_h5[b]), 1e-300))
    if rel_P > 1e-12:
        fail(f"pressure differs between yt and h5py: max relative difference {rel_P:.3e}")
    if not np.allclose(right, box, rtol=1e-12, atol=0):
        fail(f"ds.domain_right_edge {list(right)} != BoxSize {list(box)}")
    if not abs(t_yt - t) <= 1e-12 * max(abs(t), 1.0):
        fail(f"ds.current_time {t_yt} != Time {t}")
    print(f"OK: {path}: {dim}D, {len(rho_h5)} densities and pressures equal (max rel diff {max(rel, rel_P):.1e}), "
          f"BoxSize {list(box)}, Time {t}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("snapshot", nargs="?")
    ap.add_argument("--selftest", action="store_true",
                    help="write a minimal SWIFT-like snapshot to a temporary folder and check it")
    ap.add_argument("--dim", type=int, choices=(1, 2, 3), default=3, help="dimension of the --selftest file")
    a = ap.parse_args()
    if a.selftest:
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "minimal_snapshot.hdf5")
            write_minimal_snapshot(path, dim=a.dim)
            check(path)
        return
    if a.snapshot is None:
        ap.error("give a SNAPSHOT or --selftest")
    if not os.path.isfile(a.snapshot):
        fail(f"{a.snapshot}: no such file", 2)
    check(a.snapshot)


if __name__ == "__main__":
    main()
