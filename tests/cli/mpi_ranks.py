#!/usr/bin/python3
"""Across MPI ranks (mpirun --oversubscribe on any machine): the same bits for any number of ranks.

usage: mpi_ranks.py SPHTASK_BIN

1. Three scenes at 1, 2 and 4 ranks of 1 thread, and 2 ranks of 2 threads: a 3D box of supersonic
   random motions with time bins 30-33, the built-in 3D Sod tube and a 3D Sedov blast. Every
   dataset of every snapshot must equal the lone run's bit for bit, and so must statistics.txt
   (but its wall-clock column): each particle's sums are the same pair tasks in the same order on
   whichever rank owns it, so anything short of identity is a bug, not round-off.
2. Restart at 2 ranks: a run of 30 steps ends with a checkpoint; `--restart` at 2 ranks continues
   it to the end, and its last snapshot equals the uninterrupted lone run's. SIGUSR1 to mpirun
   (which passes it to every rank as it is; its SIGTERM is followed by SIGKILL a second later)
   mid-run: one checkpoint, the "stopped" message, and a restart at 4 ranks ends in the same bits.
3. Bad input (each rank reads its share of the particles, rank r the r-th of R): a file every
   rank finds bad (a missing dataset; two particles of different shares with one ID) gives exit 2
   and one error line, rank 0's, as one rank would word it; a bad value in one rank's share gives
   exit 2 and one line naming that rank, the file, dataset and particle (rank 0's share; rank 1's
   in a file only rank 1 reads, mpirun's MPMD form). None leaves an output directory.
Skipped (77) where mpirun is not installed.
"""
import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402
import checks  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ICS = os.path.join(HERE, "..", "..", "tools", "ics")
PY = "/usr/bin/python3"
# OpenMPI refuses root unless told, and more ranks than cores unless oversubscribed. Under
# AddressSanitizer, LeakSanitizer is off for the ranks: what it finds there at exit is OpenMPI's
# own (its plugins are unloaded by then, so no suppression can name them); every other test
# checks this project's leaks.
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1",
           ASAN_OPTIONS=":".join(filter(None, [os.environ.get("ASAN_OPTIONS"), "detect_leaks=0"])))


def mpirun(ranks, args, **kw):
    return [shutil.which("mpirun"), "-np", str(ranks), *args]


def run(cmd, timeout=120, **kw):
    return subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=budget.seconds(timeout), **kw)


def datasets(path):
    out = {}
    with h5py.File(path) as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def differences(a, b):
    """Datasets of snapshot b that are not bitwise those of a."""
    da, db = datasets(a), datasets(b)
    if sorted(da) != sorted(db):
        return [f"datasets {sorted(set(da) ^ set(db))}"]
    return [k for k in da if da[k].shape != db[k].shape or da[k].tobytes() != db[k].tobytes()]


def statistics_without_wall(d):
    with open(os.path.join(d, "statistics.txt")) as f:
        return [line.rsplit(" ", 1)[0] for line in f if not line.startswith("#")]


def main():
    sph = sys.argv[1]
    if shutil.which("mpirun") is None:
        print("skipped: mpirun is not installed (openmpi-bin)")
        return 77
    tmp = tempfile.mkdtemp(prefix="sphtask_mpi_")
    failures = []
    try:
        box = os.path.join(tmp, "box.hdf5")
        sedov = os.path.join(tmp, "sedov.hdf5")
        subprocess.run([PY, os.path.join(ICS, "make_box.py"), "--dim", "3", "--n", "16", "--flow", "random",
                        "--vrms", "2", "-o", box], check=True, capture_output=True)
        subprocess.run([PY, os.path.join(ICS, "make_sedov.py"), "--dim", "3", "--res", "16", "-o", sedov],
                       check=True, capture_output=True)
        scenes = {"box with time bins": ["-i", box, "--steps", "40"],
                  "Sod 3D": ["--default-res", "12", "--t-end", "0.05"],
                  "Sedov 3D": ["-i", sedov, "--t-end", "0.02", "--snapshot-dt", "0.01"]}
        for name, args in scenes.items():
            runs = {}
            for ranks, threads in ((1, 1), (2, 1), (4, 1), (2, 2)):
                out = os.path.join(tmp, f"{name.split()[0]}_{ranks}x{threads}")
                r = run(mpirun(ranks, [sph, *args, "-t", str(threads), "-o", out, "-q"]))
                if r.returncode != 0:
                    failures.append(f"{name}, {ranks} ranks: exit {r.returncode}: {r.stderr.strip()[-300:]}")
                    continue
                runs[(ranks, threads)] = out
            lone = runs.get((1, 1))
            for key, out in runs.items():
                if key == (1, 1) or lone is None:
                    continue
                snaps = sorted(glob.glob(os.path.join(lone, "snapshot_*.hdf5")))
                for s in snaps:
                    other = os.path.join(out, os.path.basename(s))
                    diff = differences(s, other) if os.path.exists(other) else ["missing"]
                    if diff:
                        failures.append(f"{name}, {key[0]} ranks x {key[1]} threads, {os.path.basename(s)}: {diff}")
                if statistics_without_wall(lone) != statistics_without_wall(out):
                    failures.append(f"{name}, {key[0]} ranks x {key[1]} threads: statistics.txt differs")
            print(f"{name}: {len(runs)} runs, {len(glob.glob(os.path.join(lone or '', 'snapshot_*.hdf5')))} snapshots each")

        # Restart at 2 ranks from a checkpoint at step 30, against the uninterrupted lone run.
        sod = ["--default-res", "12", "--t-end", "0.05", "-q"]
        whole, part = os.path.join(tmp, "Sod_1x1"), os.path.join(tmp, "part")
        r = run(mpirun(2, [sph, *sod, "--steps", "30", "--checkpoint-dt", "1", "-t", "1", "-o", part]))
        r2 = run(mpirun(2, [sph, "--restart", os.path.join(part, "restart"), "--t-end", "0.05", "-t", "1", "-q"]))
        if r.returncode or r2.returncode:
            failures.append(f"restart at 2 ranks: exit {r.returncode}, {r2.returncode}: {(r.stderr + r2.stderr)[-300:]}")
        else:
            last = sorted(glob.glob(os.path.join(part, "snapshot_*.hdf5")))[-1]
            diff = differences(sorted(glob.glob(os.path.join(whole, "snapshot_*.hdf5")))[-1], last)
            if diff:
                failures.append(f"restart at 2 ranks: the last snapshot differs from the lone run's: {diff}")

        # SIGUSR1 to mpirun in the middle of a run of a few seconds; a restart at 4 ranks finishes it.
        long = ["--default-res", "20", "--t-end", "0.08", "--snapshot-dt", "0.04", "-q"]
        lone, split = os.path.join(tmp, "long_lone"), os.path.join(tmp, "long_split")
        run([sph, *long, "-t", "2", "-o", lone], timeout=300).check_returncode()
        proc = subprocess.Popen(mpirun(2, [sph, *long, "-t", "1", "-o", split]), env=ENV,
                                stderr=subprocess.PIPE, text=True)
        # Once the run is stepping (a fixed wait could fall in MPI's start-up on a loaded machine,
        # before the ranks handle signals).
        checks.wait_for_first_snapshot(proc, split, 60)
        time.sleep(0.2)
        proc.send_signal(signal.SIGUSR1)
        _, err = proc.communicate(timeout=budget.seconds(120))
        checkpoints = glob.glob(os.path.join(split, "restart", "checkpoint_*.hdf5"))
        if f"stopped by signal {int(signal.SIGUSR1)}" not in err or len(checkpoints) != 1:
            failures.append(f"SIGUSR1 to mpirun: exit {proc.returncode}, checkpoints {checkpoints}, {err[-300:]!r}")
        else:
            r = run(mpirun(4, [sph, "--restart", os.path.join(split, "restart"), "-t", "1", "-q"]), timeout=300)
            last = sorted(glob.glob(os.path.join(split, "snapshot_*.hdf5")))[-1]
            diff = differences(sorted(glob.glob(os.path.join(lone, "snapshot_*.hdf5")))[-1], last)
            if r.returncode or diff:
                failures.append(f"restart at 4 ranks after SIGUSR1: exit {r.returncode}, differs: {diff}")

        # Memory: a rank holds its own blocks and their halo, not every particle. A 40^3 box has
        # 8^3 blocks; at 4 ranks each holds a quarter of them and a halo one block deep, so its
        # particle arrays must be smaller than the lone run's (a store of every particle on
        # every rank would be exactly as large).
        big = os.path.join(tmp, "big.hdf5")
        subprocess.run([PY, os.path.join(ICS, "make_box.py"), "--dim", "3", "--n", "40", "-o", big],
                       check=True, capture_output=True)

        def arrays_mib(output, pattern):
            return [float(m) for m in re.findall(pattern, output)]
        lone = run([sph, "-i", big, "--steps", "2", "-t", "1", "-o", os.path.join(tmp, "big1")])
        split = run(mpirun(4, [sph, "-i", big, "--steps", "2", "-t", "1", "-o", os.path.join(tmp, "big4")]))
        whole = arrays_mib(lone.stdout, r"particle arrays ([0-9.]+) MiB")
        ranks = arrays_mib(split.stdout, r"rank \d of 4: .*particle arrays ([0-9.]+) MiB")
        if lone.returncode or split.returncode or len(whole) != 1 or len(ranks) != 4 or max(ranks) >= whole[0]:
            failures.append(f"memory at 4 ranks: exit {lone.returncode}, {split.returncode}; particle arrays "
                            f"{ranks} MiB a rank against {whole} MiB alone")
        else:
            print(f"particle arrays at 4 ranks: {ranks} MiB a rank, {whole[0]} MiB alone")

        # Bad input, every rank's or one rank's (2 ranks: rank 0 reads particles 0 .. n/2 - 1).
        def damaged(name, change):
            path = os.path.join(tmp, name + ".hdf5")
            shutil.copy(box, path)
            with h5py.File(path, "r+") as f:
                change(f)
            return path

        def set_value(dataset, index, value):
            def change(f):
                a = f[dataset][()]
                a[index] = value
                f[dataset][...] = a
            return change

        with h5py.File(box) as f:
            n = f["PartType0/Masses"].shape[0]
            id0 = int(f["PartType0/ParticleIDs"][0])
        missing = damaged("missing", lambda f: f.__delitem__("PartType0/SmoothingLength"))
        twice = damaged("twice", set_value("PartType0/ParticleIDs", n - 1, id0))
        low = damaged("low", set_value("PartType0/Masses", 7, -1.0))
        high = damaged("high", set_value("PartType0/Masses", n - 8, -1.0))
        out = os.path.join(tmp, "b")
        for label, cmd, who, words in (
                ("a missing dataset", mpirun(2, [sph, "-i", missing, "--steps", "2", "-t", "1", "-o", out]),
                 "sphtask: error: ", ["missing.hdf5", "/PartType0/SmoothingLength", "missing dataset"]),
                ("one ID in two shares", mpirun(2, [sph, "-i", twice, "--steps", "2", "-t", "1", "-o", out]),
                 "sphtask: error: ", ["twice.hdf5", "/PartType0/ParticleIDs", f"particles 0 and {n - 1} both have ID"]),
                ("a bad mass in rank 0's share", mpirun(2, [sph, "-i", low, "--steps", "2", "-t", "1", "-o", out]),
                 "sphtask: error (rank 0 of 2): ", ["low.hdf5", "/PartType0/Masses", "particle 7 "]),
                ("a bad mass in rank 1's share of its own file",
                 [shutil.which("mpirun"), "-np", "1", sph, "-i", box, "--steps", "2", "-t", "1", "-o", out, ":",
                  "-np", "1", sph, "-i", high, "--steps", "2", "-t", "1", "-o", out],
                 "sphtask: error (rank 1 of 2): ", ["high.hdf5", "/PartType0/Masses", f"particle {n - 8} "])):
            r = run(cmd)
            lines = [ln for ln in r.stderr.splitlines() if ln.startswith("sphtask: error")]
            ok = r.returncode == 2 and len(lines) == 1 and lines[0].startswith(who) and all(w in lines[0] for w in words)
            if not ok:
                failures.append(f"bad input, {label}: exit {r.returncode}, error lines {lines}")
            if os.path.exists(out):
                failures.append(f"bad input, {label}: {out} was created")
                shutil.rmtree(out, ignore_errors=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
