#!/usr/bin/python3
"""Open an sphtask snapshot (SWIFT's layout) in yt, in 1D, 2D or 3D, with ("gas", "pressure").

    import sys; sys.path.insert(0, "tools")
    import yt_snapshot
    ds = yt_snapshot.load("run/snapshot_0001.hdf5")
    ds.all_data()["gas", "pressure"]

yt.load(path) opens 3D snapshots as they are (Header/Code is "SWIFT", which yt's SWIFT frontend
looks for). This adds what yt 4.1 (Debian 12's) lacks, for our snapshots and SWIFT's alike:
  - Dimension 1 and 2: the frontend gives the dataset one periodicity entry per dimension, and yt
    then fails (IndexError at ds.field_list); the entries are padded to three here;
  - ("gas", "pressure"): yt's SPH frontends derive none; it is /PartType0/Pressures.
Run as a script, it prints the dataset's dimension, particle count and pressure range.
"""
import sys

import h5py
import numpy as np


def _dimension(path):
    with h5py.File(path, "r") as f:
        return int(np.ravel(f["Header"].attrs["Dimension"])[0])


_PADDED = None


def _padded_dataset_class():
    """yt 4.1's SWIFT frontend with three periodicity entries in 1D and 2D (made once: yt registers
    every dataset class it sees, and never picks this one by itself)."""
    global _PADDED
    if _PADDED is None:
        from yt.frontends.swift.api import SwiftDataset

        class PaddedSwiftDataset(SwiftDataset):
            @classmethod
            def _is_valid(cls, filename, *args, **kwargs):
                return False

            def _parse_parameter_file(self):
                super()._parse_parameter_file()
                p = list(self._periodicity)
                self._periodicity = tuple(p + p[:1] * (3 - len(p)))

        _PADDED = PaddedSwiftDataset
    return _PADDED


def load(path):
    """The yt dataset of snapshot `path` (any dimension), with ("gas", "pressure")."""
    import yt

    ds = yt.load(path) if _dimension(path) == 3 else _padded_dataset_class()(path)

    units = "code_mass / (code_length * code_time**2)"  # the dataset's U_M U_L^-1 U_t^-2

    def pressure(field, data):
        # (yt reads the dataset as a field it does not know, without units)
        return data.ds.arr(data["PartType0", "Pressures"].d, units)

    if ("gas", "pressure") not in ds.derived_field_list:
        ds.add_field(("gas", "pressure"), function=pressure, sampling_type="particle",
                     units=units)
    return ds


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: yt_snapshot.py SNAPSHOT")
    import yt
    yt.set_log_level(40)
    ds = load(sys.argv[1])
    P = ds.all_data()["gas", "pressure"]
    print(f"{sys.argv[1]}: {ds.dimensionality}D, {len(P)} particles, pressure {P.min()} .. {P.max()}")


if __name__ == "__main__":
    main()
