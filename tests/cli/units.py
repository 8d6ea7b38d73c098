#!/usr/bin/python3
"""InternalUnitSystem (SWIFT's section) labels the snapshots, and yt shows the units.

usage: units.py SPHTASK_BIN [--slices DIR]

The built-in 3D Sod tube and a 2D tube, run in kpc, 1e10 Msun and km/s, and the 3D tube in the
default units (cgs). Asserts:
  - /Units and /InternalCodeUnits hold the given units, with U_t = U_L / U_V;
  - every /PartType0 dataset's two "Conversion factor to (physical) CGS" attributes are
    U_M^a U_L^b U_t^c U_I^d U_T^e for its exponents (round-off: 1e-14 relative);
  - the units only label the outputs: the datasets' values are those of the cgs run, bit for bit;
  - yt.load (3D) and tools/yt_snapshot.py (2D) take them: the length unit in cm is U_L, densities
    in g/cm^3 are the dataset times its conversion factor (1e-12), and a density slice plotted in
    kpc is written (--slices DIR keeps the PNGs, for the report);
  - a non-positive unit is refused with exit code 2 and the key named.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
sys.path.insert(0, TOOLS)
KPC, MSUN10, KMS = 3.08567758e21, 1.98841e43, 1e5
UNITS = ["-P", f"InternalUnitSystem:UnitLength_in_cgs={KPC}", "-P", f"InternalUnitSystem:UnitMass_in_cgs={MSUN10}",
         "-P", f"InternalUnitSystem:UnitVelocity_in_cgs={KMS}"]
NAMES = ("Unit mass in cgs (U_M)", "Unit length in cgs (U_L)", "Unit time in cgs (U_t)", "Unit current in cgs (U_I)",
         "Unit temperature in cgs (U_T)")
EXPONENTS = ("U_M exponent", "U_L exponent", "U_t exponent", "U_I exponent", "U_T exponent")
PROBLEMS = []


def check(ok, message):
    if not ok:
        PROBLEMS.append(message)


def run(binary, args):
    res = subprocess.run([binary] + args, capture_output=True, text=True, timeout=budget.seconds(120))
    return res


def last_snapshot(out):
    return os.path.join(out, sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))[-1])


def check_file(path, wanted):
    with h5py.File(path, "r") as f:
        for group in ("Units", "InternalCodeUnits"):
            got = [float(np.ravel(f[group].attrs[n])[0]) for n in NAMES]
            check(np.allclose(got, wanted, rtol=1e-15, atol=0), f"{path}: /{group} = {got}, wanted {wanted}")
        for name, d in f["PartType0"].items():
            e = [float(np.ravel(d.attrs[k])[0]) for k in EXPONENTS]
            factor = float(np.prod([u ** x for u, x in zip(wanted, e)]))
            for key in ("Conversion factor to CGS (not including cosmological corrections)",
                        "Conversion factor to physical CGS (including cosmological corrections)"):
                got = float(np.ravel(d.attrs[key])[0])
                check(abs(got / factor - 1) < 1e-14, f"{path}: {name}: {key} = {got}, wanted {factor}")


def check_yt(path, slice_png):
    import yt
    import yt_snapshot
    yt.set_log_level(40)
    ds = yt_snapshot.load(path)
    with h5py.File(path, "r") as f:
        rho = f["PartType0/Densities"][:]
        ids = f["PartType0/ParticleIDs"][:].astype(np.int64)
        factor = float(np.ravel(f["PartType0/Densities"].attrs[
            "Conversion factor to CGS (not including cosmological corrections)"])[0])
    check(abs(float(ds.length_unit.to("cm").d) / KPC - 1) < 1e-12, f"{path}: yt's length unit is {ds.length_unit}")
    ad = ds.all_data()
    rho_yt = ad["gas", "density"].to("g/cm**3").d
    ids_yt = ad["PartType0", "ParticleIDs"].d.astype(np.int64)
    a, b = np.argsort(ids_yt), np.argsort(ids)
    rel = np.max(np.abs(rho_yt[a] / (rho[b] * factor) - 1))
    check(rel < 1e-12, f"{path}: yt's densities in g/cm^3 differ from the dataset x factor by {rel:.2e}")
    p = yt.SlicePlot(ds, "z", ("gas", "density"), center=ds.domain_center, width=(1.0, "kpc"))
    p.set_axes_unit("kpc")
    p.save(slice_png)
    check(os.path.isfile(slice_png) and os.path.getsize(slice_png) > 0, f"{path}: no slice {slice_png}")
    return f"{ds.dimensionality}D: length unit {ds.length_unit.to('kpc'):.6f}, density x {factor:.4g} -> g/cm^3"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--slices", help="keep the slice PNGs in this directory")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="sphtask_units_")
    slices = a.slices or tmp
    os.makedirs(slices, exist_ok=True)
    try:
        base = ["--default-res", "8", "-t", "2", "--t-end", "0.01", "-q"]
        runs = {}
        for name, extra in (("cgs", []), ("kpc", UNITS)):
            out = os.path.join(tmp, name)
            res = run(a.binary, base + extra + ["-o", out])
            if res.returncode != 0:
                sys.exit(f"units.py: the {name} run failed ({res.returncode}): {res.stderr.strip()}")
            runs[name] = last_snapshot(out)
        wanted = [MSUN10, KPC, KPC / KMS, 1.0, 1.0]
        check_file(runs["kpc"], wanted)
        check_file(runs["cgs"], [1.0] * 5)
        with h5py.File(runs["cgs"], "r") as f, h5py.File(runs["kpc"], "r") as g:
            same = all(np.array_equal(f["PartType0"][n][:], g["PartType0"][n][:]) for n in f["PartType0"])
        check(same, "the units changed the datasets' values")

        ic2 = os.path.join(tmp, "sod2d.hdf5")
        subprocess.run(["/usr/bin/python3", os.path.join(TOOLS, "ics", "make_sod.py"), "--dim", "2", "--res", "8",
                        "-o", ic2], check=True, capture_output=True)
        out2 = os.path.join(tmp, "kpc2d")
        res = run(a.binary, [os.path.join(TOOLS, "scenes", "sod_2d.yml"), "-P", f"InitialConditions:file_name={ic2}",
                             "--t-end", "0.05", "-t", "2", "-q", "-o", out2] + UNITS)
        if res.returncode != 0:
            sys.exit(f"units.py: the 2D run failed ({res.returncode}): {res.stderr.strip()}")
        check_file(last_snapshot(out2), wanted)
        for label, path in (("3d", runs["kpc"]), ("2d", last_snapshot(out2))):
            print(f"units.py: {check_yt(path, os.path.join(slices, f'yt_slice_{label}_kpc.png'))}")

        res = run(a.binary, base + ["-P", "InternalUnitSystem:UnitLength_in_cgs=0", "-o", os.path.join(tmp, "bad")])
        check(res.returncode == 2 and "InternalUnitSystem:UnitLength_in_cgs" in res.stderr,
              f"a zero length unit: exit {res.returncode}, {res.stderr.strip()}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if PROBLEMS:
        sys.exit("units.py: FAIL:\n  " + "\n  ".join(PROBLEMS))
    print("units.py: OK")


if __name__ == "__main__":
    main()
