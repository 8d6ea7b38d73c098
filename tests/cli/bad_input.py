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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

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


def zero_particles(f):
    for key in ("NumPart_Total", "NumPart_ThisFile"):
        a = f["Header"].attrs[key].copy()
        a[0] = 0
        f["Header"].attrs[key] = a
    for name in list(f["PartType0"].keys()):
        shape = (0,) + f["PartType0"][name].shape[1:]
        dtype = f["PartType0"][name].dtype
        del f["PartType0"][name]
        f["PartType0"].create_dataset(name, shape=shape, dtype=dtype)


def drop(name):
    def modify(f):
        del f["PartType0/" + name]
    return modify


def replace(name, make):
    def modify(f):
        n = f["PartType0/" + name].shape[0]
        del f["PartType0/" + name]
        f["PartType0"].create_dataset(name, data=make(n))
    return modify


def one_point(f):
    d = f["PartType0/Coordinates"]
    d[...] = np.full(d.shape, 0.5)


def entropy_flag_negative(f):
    f["Header"].attrs["Flag_Entropy_ICs"] = np.int32(1)
    set_value("InternalEnergy", BAD, -2.0)(f)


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
        ("zero particles", zero_particles, [], [r"NumPart_Total|no .*particles|zero"]),
        ("missing ParticleIDs", drop("ParticleIDs"), [], [r"ParticleIDs"]),
        ("Coordinates N x 2", replace("Coordinates", lambda n: np.full((n, 2), 0.5)), [], [r"Coordinates", r"shape"]),
        ("Masses as strings", replace("Masses", lambda n: np.array([b"heavy"] * n)), [], [r"Masses"]),
        ("float ParticleIDs", replace("ParticleIDs", lambda n: np.arange(1, n + 1) + 0.5), [], [r"ParticleIDs"]),
        ("negative entropy (Flag_Entropy_ICs)", entropy_flag_negative, [], [r"InternalEnergy", r"entropy", P]),
        ("BoxSize negative", set_attr("BoxSize", np.array([-1.0, 1.0, 1.0])), [], [r"BoxSize"]),
        ("IC Time after --t-end", set_attr("Time", np.float64(1.0)), ["--t-end", "0.5"], [r"--t-end 0.5", r"initial time 1"]),
        ("option --steps -5", "valid", ["--steps", "-5"], [r"--steps"]),
        ("unknown parameter key", "params:SPH:\n  resolution_etta: 1.3\n", [], [r"resolution_etta", r"did you mean"]),
        ("malformed parameter file", "params:SPH: [1, 2\n", [], [r"params\.yml"]),
        ("bad parameter value", "params:SPH:\n  CFL_condition: fast\n", [], [r"CFL_condition", r"fast"]),
        ("unknown -P key", "valid", ["-P", "Hydro:gamma=1.4"], [r"Hydro:gamma"]),
        ("--timeline-steps from step 0", "valid", ["--timeline", "tl.csv", "--timeline-steps", "0:5"],
         [r"--timeline-steps 0:5", r"numbered from 1"]),
        ("--timeline-steps 5:2", "valid", ["--timeline", "tl.csv", "--timeline-steps", "5:2"],
         [r"--timeline-steps 5:2", r"empty range"]),
        ("output directory not creatable", "valid", ["-o", "NOTADIR"], [r"cannot create the output directory"], 4),
        ("all particles at one point", one_point, [], [r"smoothing length", r"particle ID"], 3),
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
    name, how, extra, patterns = case[:4]
    expected = case[4] if len(case) > 4 else 2
    params = []
    if isinstance(how, str) and how.startswith("params:"):
        params = [os.path.join(tmp, "params.yml")]
        with open(params[0], "w") as f:
            f.write(how[len("params:"):])
        how = "valid"
    path, exists = make_file(tmp, base, name, how)
    assert exists == os.path.exists(path), name
    out = os.path.join(tmp, "out_" + re.sub(r"\W+", "_", name))
    if extra and "NOTADIR" in extra:  # an output directory below a regular file cannot be made
        blocker = os.path.join(tmp, "regular_file")
        open(blocker, "w").close()
        out = os.path.join(blocker, "out")
        extra = [a for a in extra if a not in ("-o", "NOTADIR")]
    if extra is None:  # no --steps, no --t-end
        args = [binary, "-i", path, "-o", out, "-q"]
    else:
        args = [binary, *params, "-i", path, "--steps", "1", "-o", out, "-q"] + extra
    problems = []
    try:
        r = subprocess.run(args, capture_output=True, text=True, errors="replace", timeout=budget.seconds(TIMEOUT))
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
        elif code != expected:
            problems.append(f"exit code {code}, expected {expected}")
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
                           capture_output=True, text=True, timeout=budget.seconds(TIMEOUT))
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
