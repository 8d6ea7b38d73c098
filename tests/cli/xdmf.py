#!/usr/bin/python3
"""BASENAME.xmf beside the snapshots, opened by a real XDMF reader.

usage: xdmf.py SPHTASK_BIN XDMF_READ   (XDMF_READ: tests/xdmf's libXdmf reader, or "none": skip)

The built-in Sod tube to t = 0.02 with a snapshot every 0.01 and checkpoints, then continued to
t = 0.03. After each part, libXdmf 3 (the library ParaView's XDMF reader is built on) reads
OUT/snapshot.xmf and the HDF5 data it points to. Asserts, against the snapshot files read with
h5py: one grid per snapshot, in order, named after its file; each grid's time is the snapshot's
/Header/Time and its point count the particle count; its geometry is Coordinates and it has an
attribute for every other PartType0 dataset (not for the alias links), each with as many values as the dataset and the same
sum (to round-off: the reader adds in file order).
"""
import glob
import os
import shutil
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish, run  # noqa: E402


def read_with_reader(reader, xmf):
    """[(name, time, points, {dataset: (count, sum)})] as libXdmf sees them."""
    grids = []
    for line in run([reader, xmf]).splitlines():
        words = line.split()
        if words[0] == "grid":
            grids.append((words[1], float(words[3]), int(words[5]), {}))
        else:
            grids[-1][3][words[1]] = (int(words[2]), float(words[3]))
    return grids


def compare(label, reader, out):
    snapshots = sorted(glob.glob(os.path.join(out, "snapshot_[0-9][0-9][0-9][0-9].hdf5")))
    grids = read_with_reader(reader, os.path.join(out, "snapshot.xmf"))
    check([g[0] for g in grids] == [os.path.basename(s)[:-5] for s in snapshots],
          f"{label}: grids {[g[0] for g in grids]} for snapshots {[os.path.basename(s) for s in snapshots]}")
    for (name, time, points, sets), path in zip(grids, snapshots):
        with h5py.File(path, "r") as f:
            check(time == f["Header"].attrs["Time"].item(), f"{label}: {name}: time {time}")
            part = f["PartType0"]
            n = part["Coordinates"].shape[0]
            check(points == n, f"{label}: {name}: {points} points for {n} particles")
            # (the alias names, SWIFT's, are soft links to these: one attribute per dataset)
            wanted = {k for k in part if isinstance(part.get(k, getlink=True), h5py.HardLink) and part[k].shape[0] == n}
            check(set(sets) == wanted, f"{label}: {name}: the reader sees {sorted(sets)}, the file holds {sorted(wanted)}")
            for k, (count, total) in sets.items():
                values = part[k][...].astype(np.float64)
                scale = np.abs(values).sum() or 1.0
                check(count == values.size, f"{label}: {name}/{k}: {count} values for {values.size}")
                check(abs(total - values.sum()) <= 1e-12 * scale, f"{label}: {name}/{k}: sum {total} vs {values.sum()}")
    return len(grids)


def main():
    binary, reader = sys.argv[1], sys.argv[2]
    if reader == "none":
        print("skipped: no XDMF reader was built (libXdmf from Debian's libxdmf-dev was not found)")
        sys.exit(77)
    tmp = tempfile.mkdtemp(prefix="sphtask_xdmf_")
    try:
        out = os.path.join(tmp, "out")
        run([binary, "--default-res", "8", "--t-end", "0.02", "--snapshot-dt", "0.01", "--checkpoint-dt", "0.01",
             "-q", "-o", out])
        first = compare("run", reader, out)
        check(first == 3, f"run: {first} grids for the snapshots at t = 0, 0.01, 0.02")
        run([binary, "--restart", os.path.join(out, "restart"), "--t-end", "0.03", "-q"])
        second = compare("continued", reader, out)
        check(second == first + 1, f"continued: {second} grids after {first}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    finish(f"snapshot.xmf: libXdmf reads {first} and then {second} snapshots as written")


if __name__ == "__main__":
    main()
