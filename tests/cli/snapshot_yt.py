#!/usr/bin/python3
"""The snapshots of a short built-in run are SWIFT-layout files that yt reads.

usage: snapshot_yt.py SPHTASK_BIN

Runs `sphtask --default-res 8 --steps 3 -o TMP -q -t 2` (the built-in 3D Sod tube), then
  - tests/python/check_yt.py on the last snapshot (yt.load must open it; densities and pressures
    as h5py reads them), and on the last snapshots of 1D and 2D tubes (through tools/yt_snapshot.py);
  - with h5py, that the last snapshot has /PartType0/{Coordinates, Velocities, Masses,
    SmoothingLengths, InternalEnergies, ParticleIDs, Densities, Pressures, Entropies}, each with N
    rows, the five "U_M/U_L/U_t/U_I/U_T exponent" attributes (with the right dimensions) and a
    non-empty Description;
  - Header/Time of the last snapshot equals the time after step 3 (printed by a second run without
    -q) and of the first is 0; NumPart_Total matches the datasets; the total mass is the tube's;
  - no *.tmp file is left anywhere under TMP.
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK_YT = os.path.join(HERE, "..", "python", "check_yt.py")
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
GAMMA = 5.0 / 3.0
# (M, L, t, I, T) exponents of each promised dataset.
DATASETS = {
    "Coordinates": (0, 1, 0, 0, 0),
    "Velocities": (0, 1, -1, 0, 0),
    "Masses": (1, 0, 0, 0, 0),
    "SmoothingLengths": (0, 1, 0, 0, 0),
    "InternalEnergies": (0, 2, -2, 0, 0),
    "ParticleIDs": (0, 0, 0, 0, 0),
    "Densities": (1, -3, 0, 0, 0),
    "Pressures": (1, -1, -2, 0, 0),
    "Entropies": (1 - GAMMA, 3 * GAMMA - 1, -2, 0, 0),  # A = P / rho^gamma
}
UNITS = ("U_M", "U_L", "U_t", "U_I", "U_T")
VECTORS = ("Coordinates", "Velocities")
TOTAL_MASS = 0.5 * (1.0 + 0.125) * 0.125**2  # rho 1 | 0.125 over half of a 1 x 1/8 x 1/8 tube


def scalar(v):
    return np.ravel(v)[0]


def text(v):
    v = scalar(v) if isinstance(v, np.ndarray) else v
    return v.decode() if isinstance(v, bytes) else str(v)


def check_snapshot(path, t_expected, problems):
    with h5py.File(path, "r") as f:
        hd = f["Header"].attrs
        n = int(scalar(hd["NumPart_Total"]))
        t = float(scalar(hd["Time"]))
        if not abs(t - t_expected) <= 1e-6 * abs(t_expected):
            problems.append(f"Header/Time {t!r}, expected {t_expected!r} (the time after step 3)")
        if int(scalar(hd["NumPart_ThisFile"])) != n:
            problems.append("NumPart_ThisFile[0] != NumPart_Total[0]")
        g = f["PartType0"]
        for name, exps in DATASETS.items():
            if name not in g:
                problems.append(f"/PartType0/{name} missing")
                continue
            d = g[name]
            shape = (n, 3) if name in VECTORS else (n,)
            if d.shape != shape:
                problems.append(f"{name}: shape {d.shape}, expected {shape}")
            for unit, e in zip(UNITS, exps):
                key = f"{unit} exponent"
                if key not in d.attrs:
                    problems.append(f"{name}: no '{key}' attribute")
                elif not abs(float(scalar(d.attrs[key])) - e) < 1e-6:
                    problems.append(f"{name}: '{key}' is {float(scalar(d.attrs[key]))}, expected {e:.6g}")
            if "Description" not in d.attrs or not text(d.attrs["Description"]).strip():
                problems.append(f"{name}: no (or an empty) Description")
        if not problems:
            m = g["Masses"][:]
            if not abs(m.sum() - TOTAL_MASS) <= 1e-12 * TOTAL_MASS:
                problems.append(f"total mass {m.sum()!r}, expected {TOTAL_MASS!r}")
            ids = g["ParticleIDs"][:]
            if len(np.unique(ids)) != n:
                problems.append("ParticleIDs are not unique")
            for name in ("Densities", "Pressures", "SmoothingLengths", "InternalEnergies", "Entropies"):
                if not np.all(np.isfinite(g[name][:]) & (g[name][:] > 0)):
                    problems.append(f"{name}: not all finite and > 0")
    return n, t


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: snapshot_yt.py SPHTASK_BIN")
    binary = os.path.abspath(sys.argv[1])
    tmp = tempfile.mkdtemp(prefix="sphtask_snapshot_yt_")
    problems = []
    try:
        out = os.path.join(tmp, "run")
        args = [binary, "--default-res", "8", "--steps", "3", "-o", out, "-q", "-t", "2"]
        r = subprocess.run(args, capture_output=True, text=True, timeout=budget.seconds(60))
        if r.returncode != 0:
            print(f"snapshot_yt.py: FAIL: sphtask exit {r.returncode}: {r.stderr.strip()}")
            return 1
        if r.stdout.strip() or r.stderr.strip():
            problems.append(f"output with -q: {(r.stdout + r.stderr).strip().splitlines()[0]!r}")
        snaps = sorted(glob.glob(os.path.join(out, "snapshot_*.hdf5")))
        if len(snaps) < 2 or os.path.basename(snaps[0]) != "snapshot_0000.hdf5":
            print(f"snapshot_yt.py: FAIL: expected snapshot_0000.hdf5 and a final one, got "
                  f"{[os.path.basename(s) for s in snaps]}")
            return 1
        last = snaps[-1]

        # The time after step 3, from a verbose run of the same thing (same result: deterministic).
        v = subprocess.run(args[:-4] + [os.path.join(tmp, "verbose"), "-t", "2"],
                           capture_output=True, text=True, timeout=budget.seconds(60))
        m = re.search(r"^step\s+3\s+t\s+(\S+)", v.stdout, re.M)
        if v.returncode != 0 or not m:
            print(f"snapshot_yt.py: FAIL: verbose run: exit {v.returncode}, no 'step 3' line")
            return 1
        t3 = float(m.group(1))

        n, t = check_snapshot(last, t3, problems)
        with h5py.File(snaps[0], "r") as f:
            if float(scalar(f["Header"].attrs["Time"])) != 0.0:
                problems.append("snapshot_0000.hdf5: Header/Time is not 0")

        leftovers = [os.path.relpath(os.path.join(d, x), tmp) for d, _, files in os.walk(tmp)
                     for x in files if x.endswith(".tmp")]
        if leftovers:
            problems.append(f"temporary files left: {leftovers}")

        # yt on the 3D tube's last snapshot, and on 1D and 2D tubes (3 steps of tools/scenes/sod_*d.yml).
        checked = [last]
        for dim, res in ((1, 20), (2, 8)):
            ic, run_dir = os.path.join(tmp, f"sod{dim}d.hdf5"), os.path.join(tmp, f"run{dim}d")
            subprocess.run([sys.executable, os.path.join(TOOLS, "ics", "make_sod.py"), "--dim", str(dim), "--res",
                            str(res), "-o", ic], check=True, capture_output=True)
            r = subprocess.run([binary, os.path.join(TOOLS, "scenes", f"sod_{dim}d.yml"), "-P",
                                f"InitialConditions:file_name={ic}", "--steps", "3", "-o", run_dir, "-q", "-t", "2"],
                               capture_output=True, text=True, timeout=budget.seconds(60))
            if r.returncode != 0:
                problems.append(f"{dim}D Sod run: exit {r.returncode}: {r.stderr.strip()}")
                continue
            checked.append(sorted(glob.glob(os.path.join(run_dir, "snapshot_*.hdf5")))[-1])
        for snap in checked:
            y = subprocess.run([sys.executable, CHECK_YT, snap], capture_output=True, text=True,
                               timeout=budget.seconds(120))
            print(y.stdout.strip().replace(tmp, "TMP"))
            if y.returncode != 0 or not y.stdout.startswith("OK"):
                problems.append(f"check_yt.py exit {y.returncode}: {(y.stdout + y.stderr).strip()[-400:]}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    if problems:
        print("snapshot_yt.py: FAIL:\n  " + "\n  ".join(p.replace(tmp, "TMP") for p in problems))
        return 1
    print(f"snapshot_yt.py: OK: {os.path.basename(last)}: {n} particles, Time {t:.7g}, "
          f"{len(DATASETS)} datasets with units and Description, no *.tmp left")
    return 0


if __name__ == "__main__":
    sys.exit(main())
