#!/usr/bin/python3
"""Command-line options written the way the README shows them, end to end on the built-in scene.

usage: options.py SPHTASK_BIN

  - `--snapshot-times a,b` (one argument, comma separated) writes snapshots at exactly t = 0, a, b
    and the final time, and so does the same list given as `-P Snapshots:output_times=[a,b]`;
  - `--snapshot-times a` followed by a positional parameter file takes one time, not the file;
  - each progress line ends with the fraction done (of the simulated time, or of --steps) and an
    estimate of the wall time left;
  - a second run into the same folder warns that it replaces the first run's snapshots and logs;
  - -P Snapshots:compression=4 stores every dataset shuffled and deflated at level 4; level 10 is
    refused with exit code 2;
  - a malformed list (`--snapshot-times 0.002,x`) is refused with exit code 2 and one error line.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
T_END = 0.01
BASE = ["--default-res", "8", "-t", "2", "--t-end", str(T_END)]


def run(binary, out, extra):
    res = subprocess.run([binary] + BASE + extra + ["-o", out], capture_output=True, text=True,
                         timeout=budget.seconds(60))
    return res


def snapshot_times(out):
    names = sorted(f for f in os.listdir(out) if f.startswith("snapshot_") and f.endswith(".hdf5"))
    times = []
    for name in names:
        with h5py.File(os.path.join(out, name), "r") as f:
            times.append(float(f["Header"].attrs["Time"]))
    return times


def expect_times(label, times, wanted):
    # Output times are hit exactly (the steps are cut short to end on them): round-off only.
    if len(times) != len(wanted) or any(abs(t - w) > 1e-12 * max(1.0, abs(w)) for t, w in zip(times, wanted)):
        sys.exit(f"options.py: {label}: snapshots at {times}, wanted {wanted}")
    print(f"{label}: snapshots at {times}")


def main():
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_options_")
    try:
        wanted = [0.0, 0.002, 0.005, T_END]
        for label, extra in [("--snapshot-times 0.002,0.005", ["--snapshot-times", "0.002,0.005"]),
                             ("-P Snapshots:output_times=[0.002,0.005]",
                              ["-P", "Snapshots:output_times=[0.002,0.005]"])]:
            out = os.path.join(tmp, f"run{len(os.listdir(tmp))}")
            res = run(binary, out, extra)
            if res.returncode != 0:
                sys.exit(f"options.py: {label} failed ({res.returncode}): {res.stderr.strip()}")
            expect_times(label, snapshot_times(out), wanted)

        # One time, then a parameter file as the positional argument (its IC: the first run's t = 0
        # snapshot): the file must not be taken as a second time.
        params = os.path.join(tmp, "params.yml")
        with open(params, "w") as f:
            f.write("InitialConditions:\n  file_name: " + os.path.join(tmp, "run0", "snapshot_0000.hdf5") +
                    "\n  periodic: 1\nTimeIntegration:\n  time_end: " + str(T_END) + "\n")
        out = os.path.join(tmp, "positional")
        res = subprocess.run([binary, "--snapshot-times", "0.004", params, "-t", "2", "-o", out], capture_output=True,
                             text=True, timeout=budget.seconds(60))
        if res.returncode != 0:
            sys.exit(f"options.py: --snapshot-times 0.004 FILE failed ({res.returncode}): {res.stderr.strip()}")
        expect_times("--snapshot-times 0.004 FILE", snapshot_times(out), [0.0, 0.004, T_END])

        # The progress lines end with the fraction done and the wall time left: the simulated
        # time's fraction (printed to 0.1%), or the steps' when --steps comes first.
        res = run(binary, os.path.join(tmp, "progress"), [])
        lines = re.findall(r"^step\s+\d+\s+t (\S+) .*  (\d+\.\d)% done, ~(.+) left$", res.stdout, re.M)
        if res.returncode != 0 or not lines or any(abs(float(p) - 100 * float(t) / T_END) > 0.051 for t, p, _ in lines):
            sys.exit(f"options.py: progress lines without the right '% done': {res.stdout[:400]}")
        res = run(binary, os.path.join(tmp, "progress_steps"), ["--steps", "4"])
        done = re.findall(r"  (\d+\.\d)% done", res.stdout)
        if done != ["25.0", "50.0", "75.0", "100.0"]:
            sys.exit(f"options.py: --steps 4: progress {done}, wanted 25, 50, 75, 100%")
        print(f"progress: {len(lines)} lines with the simulated time's fraction; --steps 4: {done}")

        # A new run into a folder with an earlier run's outputs says what it replaces.
        res = run(binary, os.path.join(tmp, "progress"), ["-q"])
        if res.returncode != 0 or not re.search(r"this run replaces an earlier run's \d+ snapshots "
                                                r"\(snapshot_0000.hdf5 \.\. snapshot_\d{4}.hdf5\), timesteps.txt, "
                                                r"statistics.txt", res.stderr):
            sys.exit(f"options.py: a second run into the same folder: exit {res.returncode}, stderr {res.stderr!r}")
        print(f"second run into a folder: {res.stderr.strip()}")

        # Snapshots:compression: every dataset through shuffle and deflate at that level.
        out = os.path.join(tmp, "compressed")
        res = run(binary, out, ["-P", "Snapshots:compression=4"])
        if res.returncode != 0:
            sys.exit(f"options.py: Snapshots:compression=4 failed ({res.returncode}): {res.stderr.strip()}")
        with h5py.File(os.path.join(out, "snapshot_0001.hdf5"), "r") as f:
            filters = {name: (d.compression, d.compression_opts, d.shuffle) for name, d in f["PartType0"].items()
                       if isinstance(d, h5py.Dataset)}
        if not filters or any(v != ("gzip", 4, True) for v in filters.values()):
            sys.exit(f"options.py: Snapshots:compression=4: datasets stored as {filters}")
        print(f"Snapshots:compression=4: {len(filters)} datasets shuffled and deflated at level 4")
        res = run(binary, os.path.join(tmp, "bad_level"), ["-P", "Snapshots:compression=10"])
        if res.returncode != 2 or "Snapshots:compression" not in res.stderr:
            sys.exit(f"options.py: Snapshots:compression=10: exit {res.returncode}, {res.stderr.strip()}")

        res = run(binary, os.path.join(tmp, "bad"), ["--snapshot-times", "0.002,x"])
        lines = [l for l in res.stderr.strip().splitlines() if l]
        if res.returncode != 2 or len(lines) != 1 or "error" not in lines[0]:
            sys.exit(f"options.py: --snapshot-times 0.002,x: exit {res.returncode}, stderr {lines}")
        print(f"--snapshot-times 0.002,x: exit 2, {lines[0]}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
