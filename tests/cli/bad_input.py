#!/usr/bin/python3
"""sphtask on bad initial conditions and bad options: exit 2 with one clear line, no output.

usage: bad_input.py SPHTASK_BIN

Every IC case is run as `sphtask -i BAD.hdf5 --steps 1 -o TMP/out -q`; the option cases use a
valid IC. Each run must
  - end within 30 s with exit code 2 (not a crash, not another code);
  - print exactly one line on stderr, starting with "sphtask: error:", and nothing on stdout (-q);
  - name the file (its basename) and the dataset / attribute, and for a problem with one particle
    "particle <index>" (the index in the file);
  - print no Python / HDF5 noise (no "Traceback", no "HDF5-DIAG" error stack);
  - leave TMP/out uncreated (no half-written output).
The bad files are made from a valid 6x6x6 lattice (unit box, 3D) written with swift_ic.write_ic and
then broken with h5py directly (write_ic itself refuses bad data).
Prints a table (case, exit code, message) and exits 1 listing the failed cases if any.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "ics"))
from swift_ic import write_ic  # noqa: E402

TIMEOUT = 30
BAD = 17            # the particle that is broken in the per-particle cases
NOISE = re.compile(r"Traceback|HDF5-DIAG|#\d{3}:|H5[A-Z]\w*\(\)|terminate called|Segmentation|Aborted")


def write_base(path, n=6):
    g = (np.arange(n) + 0.5) / n
    x = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    write_ic(path, x, np.zeros_like(x), 1.0 / n**3, 1.2348 / n, 1.5, None, 1.0, 3)
    return len(x)


def set_value(name, index, value, column=None):
    """A modifier that sets /PartType0/name[index] (or [index, column]) to value."""
    def modify(f):
        d = f["PartType0"][name]
        a = d[...]
        if column is None:
            a[index] = value
        else:
            a[index, column] = value
        d[...] = a
    return modify


def set_attr(name, value):
    def modify(f):
        f["Header"].attrs[name] = value
    return modify


def drop_masses(f):
    del f["PartType0/Masses"]
    if "MassTable" in f["Header"].attrs:
        del f["Header"].attrs["MassTable"]


def more_than_stored(f):
    n = int(f["Header"].attrs["NumPart_Total"][0]) + 10
    for key in ("NumPart_Total", "NumPart_ThisFile"):
        a = f["Header"].attrs[key].copy()
        a[0] = n
        f["Header"].attrs[key] = a


def duplicate_ids(f):
    d = f["PartType0/ParticleIDs"]
    a = d[...]
    a[BAD] = a[3]
    d[...] = a


def flat_2d_with_z(f):
    # Dimension 2 in a 3D lattice: z varies (particle 1 is the first whose z differs from particle 0's).
    f["Header"].attrs["Dimension"] = np.int32(2)


P = rf"particles? {BAD}\b"  # "particle 17 (ID 18) ..."


def cases():
    """(name, how to make the file (or None for the special cases), extra args, regexes the message must match)."""
    return [
        ("no such file", "missing", [], [r"no_such_file\.hdf5"]),
        ("text file named .hdf5", "text", [], [r"text_file\.hdf5"]),
        ("empty file", "empty", [], [r"empty_file\.hdf5"]),
        ("truncated file", "truncated", [], [r"truncated\.hdf5"]),
        ("missing Masses, no MassTable", drop_masses, [], [r"Masses"]),
        ("NumPart_Total > datasets", more_than_stored, [], [r"NumPart_Total|Coordinates|Masses|Velocities"]),
        ("NaN coordinate", set_value("Coordinates", BAD, np.nan, 1), [], [r"Coordinates", P]),
        ("inf velocity", set_value("Velocities", BAD, np.inf, 0), [], [r"Velocities", P]),
        ("NaN InternalEnergy", set_value("InternalEnergy", BAD, np.nan), [], [r"InternalEnergy", P]),
        ("zero mass", set_value("Masses", BAD, 0.0), [], [r"Masses", P]),
        ("negative mass", set_value("Masses", BAD, -1e-3), [], [r"Masses", P]),
        ("zero SmoothingLength", set_value("SmoothingLength", BAD, 0.0), [], [r"SmoothingLength", P]),
        ("negative InternalEnergy", set_value("InternalEnergy", BAD, -1.0), [], [r"InternalEnergy", P]),
        ("x = 1.2 in unit box", set_value("Coordinates", BAD, 1.2, 0), [], [r"Coordinates", P]),
        ("negative coordinate", set_value("Coordinates", BAD, -0.01, 2), [], [r"Coordinates", P]),
        ("duplicate ParticleIDs", duplicate_ids, [], [r"ParticleIDs", rf"particles? (3 and )?{BAD}\b"]),
        ("Dimension = 4", set_attr("Dimension", np.int32(4)), [], [r"Dimension"]),
        ("Dimension = 2, z varies", flat_2d_with_z, [], [r"Dimension", r"Coordinates", r"particles? 1\b"]),
        ("NumFilesPerSnapshot = 2", set_attr("NumFilesPerSnapshot", np.int32(2)), [], [r"NumFilesPerSnapshot"]),
        # option cases (valid IC)
        ("option --bogus", "valid", ["--bogus"], [r"--bogus"]),
        ("option -t -1", "valid", ["-t", "-1"], [r"-t\b|--threads|threads"]),
        ("no --t-end with -i", "valid", None, [r"--t-end"]),
        ("--t-end 0 at Time 0", "valid", ["--t-end", "0"], [r"t-end|end time"]),
    ]


def make_file(tmp, base, name, how):
    stem = re.sub(r"\W+", "_", name).strip("_").lower()
    if how == "valid":
        return base, True
    if how == "missing":
        return os.path.join(tmp, "no_such_file.hdf5"), False
    if how == "text":
        path = os.path.join(tmp, "text_file.hdf5")
        with open(path, "w") as f:
            f.write("this is not an HDF5 file\n" * 20)
        return path, True
    if how == "empty":
        path = os.path.join(tmp, "empty_file.hdf5")
        open(path, "w").close()
        return path, True
    if how == "truncated":
        path = os.path.join(tmp, "truncated.hdf5")
        with open(base, "rb") as f:
            data = f.read()
        with open(path, "wb") as f:
            f.write(data[: len(data) // 2])
        return path, True
    path = os.path.join(tmp, f"bad_{stem}.hdf5")
    shutil.copyfile(base, path)
    with h5py.File(path, "r+") as f:
        how(f)
    return path, True


def run_case(binary, tmp, base, case):
    name, how, extra, patterns = case
    path, exists = make_file(tmp, base, name, how)
    assert exists == os.path.exists(path), name
    out = os.path.join(tmp, "out_" + re.sub(r"\W+", "_", name))
    if extra is None:  # no --steps, no --t-end
        args = [binary, "-i", path, "-o", out, "-q"]
    else:
        args = [binary, "-i", path, "--steps", "1", "-o", out, "-q"] + extra
    problems = []
    try:
        r = subprocess.run(args, capture_output=True, text=True, errors="replace", timeout=TIMEOUT)
        code, stdout, stderr = r.returncode, r.stdout, r.stderr
    except subprocess.TimeoutExpired as e:
        code, stdout, stderr = "timeout", e.stdout or "", e.stderr or ""
        if isinstance(stdout, bytes):
            stdout, stderr = stdout.decode(errors="replace"), (stderr or b"").decode(errors="replace")
        problems.append(f"hung: no exit within {TIMEOUT} s")
    lines = stderr.splitlines()
    if code != "timeout":
        if code < 0:
            problems.append(f"killed by signal {-code}")
        elif code != 2:
            problems.append(f"exit code {code}, expected 2")
    if len(lines) != 1:
        problems.append(f"{len(lines)} lines on stderr, expected 1")
    message = lines[0] if lines else ""
    if lines and not message.startswith("sphtask: error:"):
        problems.append("stderr does not start with 'sphtask: error:'")
    if NOISE.search(stderr) or NOISE.search(stdout):
        problems.append("Python/HDF5/C++ runtime noise in the output")
    if stdout.strip():
        problems.append(f"stdout not empty with -q: {stdout.strip().splitlines()[0]!r}")
    needed = list(patterns)
    if how != "valid":
        needed.append(re.escape(os.path.basename(path)))
    for p in dict.fromkeys(needed):
        if not re.search(p, message):
            problems.append(f"message does not match /{p}/")
    if os.path.exists(out):
        problems.append(f"output {os.path.basename(out)} was created")
    return name, code, message if len(lines) <= 1 else " | ".join(lines[:4]), problems


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: bad_input.py SPHTASK_BIN")
    binary = os.path.abspath(sys.argv[1])
    tmp = tempfile.mkdtemp(prefix="sphtask_bad_input_")
    try:
        base = os.path.join(tmp, "valid.hdf5")
        write_base(base)
        # The valid file itself must run, so that the failures below are about the breakage only.
        r = subprocess.run([binary, "-i", base, "--steps", "1", "-o", os.path.join(tmp, "ok"), "-q"],
                           capture_output=True, text=True, timeout=TIMEOUT)
        if r.returncode != 0 or not os.path.isfile(os.path.join(tmp, "ok", "snapshot_0001.hdf5")):
            print(f"bad_input.py: the valid base IC fails: exit {r.returncode}: {r.stderr.strip()}")
            return 1
        results = [run_case(binary, tmp, base, c) for c in cases()]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    w = max(len(r[0]) for r in results)
    print(f"{'case':<{w}}  exit  message")
    for name, code, message, _ in results:
        print(f"{name:<{w}}  {str(code):>4}  {message.replace(tmp, 'TMP')}")
    failed = [(n, p) for n, _, _, p in results if p]
    if failed:
        print(f"\nFAILED {len(failed)} of {len(results)} cases:")
        for n, p in failed:
            print(f"  {n}: {'; '.join(s.replace(tmp, 'TMP') for s in p)}")
        return 1
    print(f"\nall {len(results)} cases OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
