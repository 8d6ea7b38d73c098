#!/usr/bin/python3
"""used_parameters.yml, read by a second YAML reader (PyYAML) and used as a parameter file.

usage: used_parameters.py SPHTASK_BIN

A run with options whose text is awkward in YAML (an output directory with a quote, a colon and a
hash; explicit output times; no time-step limit), from an IC file (the built-in scene's first
snapshot; a parameter file must name one), writes used_parameters.yml.
Asserts:
  - PyYAML (an independent reader, YAML 1.1) reads it: one mapping per section, numbers as numbers,
    texts as texts (the directory exactly as given), output_times as a list of numbers;
  - the file given back to sphtask as its parameter file runs, and that run's used_parameters.yml
    is the same file (the round trip the engine's unit test makes, through the command line).
"""
import os
import shutil
import sys
import tempfile

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish, run  # noqa: E402


def sphtask(binary, *args):
    run([binary, *args])


def main():
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_used_parameters_")
    try:
        sphtask(binary, "--default-res", "4", "--steps", "1", "-q", "-o", os.path.join(tmp, "scene"))
        ic = os.path.join(tmp, "ic #1.hdf5")
        shutil.copy(os.path.join(tmp, "scene", "snapshot_0000.hdf5"), ic)
        out = os.path.join(tmp, "run: it's #1")
        sphtask(binary, "-i", ic, "--steps", "2", "-q", "-o", out, "--snapshot-times", "0.001,0.002")
        path = os.path.join(out, "used_parameters.yml")
        with open(path) as f:
            text = f.read()
        doc = yaml.safe_load(text)
        check(isinstance(doc, dict) and all(isinstance(v, dict) for v in doc.values()),
              "not one mapping per section")
        sph, snaps = doc.get("SPH", {}), doc.get("Snapshots", {})
        check(sph.get("resolution_eta") == 1.2348, f"SPH:resolution_eta read as {sph.get('resolution_eta')!r}")
        check(sph.get("kernel") == "cubic_spline", f"SPH:kernel read as {sph.get('kernel')!r}")
        check(snaps.get("output_dir") == out, f"Snapshots:output_dir read as {snaps.get('output_dir')!r}")
        check(doc.get("InitialConditions", {}).get("file_name") == ic, "InitialConditions:file_name is not the IC")
        check(snaps.get("output_times") == [0.001, 0.002], f"Snapshots:output_times read as {snaps.get('output_times')!r}")
        check(doc.get("TimeIntegration", {}).get("max_steps") == 2, "TimeIntegration:max_steps is not the number 2")

        # The file as a parameter file: same parameters, so the same file (output_dir included:
        # the second run writes where the first one did, into a copy).
        copy = os.path.join(tmp, "params.yml")
        shutil.copy(path, copy)
        shutil.rmtree(out)
        sphtask(binary, copy, "-q")
        with open(path) as f:
            again = f.read()
        check(again == text, "used_parameters.yml given back as the parameter file gives another file")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    finish("used_parameters.yml: read by PyYAML as written, and read back by sphtask to the same file")


if __name__ == "__main__":
    main()
