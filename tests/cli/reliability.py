#!/usr/bin/python3
"""Trying to break the engine as a hostile user would: every case must end with the right exit code
and one clear message, and leave no file that looks complete but is not.

usage: reliability.py SPHTASK_BIN [--report]

--report: print each case's exit code and message without asserting (to see what a build does).
Items refer to the issue "Nothing lost, nothing silent" (1-13). Exit codes: 0 done, 2 bad input or
options, 3 numerical failure, 4 output could not be written, 5 stopped by a signal.
"""
import glob
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402
from checks import wait_for_first_snapshot  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
BIN = None
TMP = None
REPORT = False
ROWS, PROBLEMS = [], []


def sphtask(*args, timeout=60, limits=None, input_=None):
    """(exit code, stderr's last line) of one run."""
    timeout = budget.seconds(timeout)
    def pre():
        for what, value in (limits or {}).items():
            resource.setrlimit(what, (value, value))
    r = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, timeout=timeout,
                       preexec_fn=pre if limits else None, input=input_)
    lines = [line for line in r.stderr.strip().splitlines() if line.strip()]
    return r.returncode, (lines[-1] if lines else ""), r.stdout + r.stderr


def box_ic(name, n=12, h_scale=1.0, extra=None):
    path = os.path.join(TMP, name + ".hdf5")
    subprocess.run([sys.executable, os.path.join(TOOLS, "ics", "make_box.py"), "--dim", "3", "--n", str(n),
                    "--flow", "random", "-o", path], check=True, capture_output=True)
    with h5py.File(path, "r+") as f:
        f["PartType0/SmoothingLength"][...] *= h_scale
        if extra:
            extra(f)
    return path


def case(item, name, code, message, expect_code, expect_text=None, checks=()):
    ok = code == expect_code and (expect_text is None or expect_text in message)
    bad = [what for what, good in checks if not good]
    ROWS.append((item, name, code, message))
    if not REPORT and (not ok or bad):
        why = f"exit {code} (expected {expect_code}), message {message!r}" + \
              (f" (expected to contain {expect_text!r})" if expect_text and expect_text not in message else "")
        PROBLEMS.append(f"{item} {name}: {why}; " + "; ".join(bad) if bad else f"{item} {name}: {why}")


def files(d, pattern="*"):
    return sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, pattern)))


def snapshot_time(path):
    with h5py.File(path, "r") as f:
        return float(np.ravel(f["Header"].attrs["Time"])[0])


# ---- 1: the cell grid from the IC's smoothing lengths ------------------------------------------

def item1():
    good = box_ic("good")
    ref = os.path.join(TMP, "out_good")
    sphtask("-i", good, "--steps", "0", "--t-end", "1", "-q", "-o", ref)
    with h5py.File(os.path.join(ref, "snapshot_0000.hdf5")) as f:
        h_ref = f["PartType0/SmoothingLengths"][...]
    for scale, label in ((1e-2, "h 100 x too small"), (1e-4, "h 10^4 x too small"), (5.0 / 0.1, "h larger than the box")):
        ic = box_ic("h_%g" % scale, h_scale=scale)
        out = os.path.join(TMP, "out_h_%g" % scale)
        t0 = time.time()
        code, msg, _ = sphtask("-i", ic, "--steps", "0", "--t-end", "1", "-q", "-o", out)
        wall = time.time() - t0
        checks = [(f"took {wall:.1f} s", wall < 20)]
        if code == 0:
            with h5py.File(os.path.join(out, "snapshot_0000.hdf5")) as f:
                worst = float(np.max(np.abs(f["PartType0/SmoothingLengths"][...] / h_ref - 1)))
            # both runs converge h to SPH:h_tolerance 1e-4 from different first guesses
            checks.append((f"h differs from the good IC's by {worst:.2e} (> 1e-3)", worst < 1e-3))
        case("1/12", label, code, msg, 0, None, checks)
    code, msg, _ = sphtask("-i", box_ic("h_dry", h_scale=1e-4), "--dry-run", "--t-end", "1")
    case("1", "dry run, h 10^4 x too small", code, msg, 0)
    # a 1000-particle clump with the right h in a periodic box much larger than it
    for side in (1.0, 10.0):
        def clump(f, side=side):
            x = f["PartType0/Coordinates"][...]
            f["PartType0/Coordinates"][...] = side * 0.5 + (x - 0.5) * 0.1
            f["Header"].attrs["BoxSize"] = side
            f["PartType0/SmoothingLength"][...] *= 0.1
            f["PartType0/Masses"][...] *= 1.0
        ic = box_ic("clump_%g" % side, n=10, extra=clump)
        code, msg, _ = sphtask("-i", ic, "--steps", "2", "--t-end", "1", "-q", "-o", os.path.join(TMP, "out_clump"))
        case("1", f"1000-particle clump in a periodic box of side {side:g}", code, msg, 0)


# ---- 2: the checkpoint schedule ------------------------------------------------------------------

def item2():
    out = os.path.join(TMP, "out_ckdt")
    sphtask("--default-res", 8, "--t-end", "0.04", "--checkpoint-dt", "0.01", "-q", "-o", out)
    try:
        code, msg, _ = sphtask("--restart", os.path.join(out, "restart"), "--checkpoint-dt", "0", "--t-end", "0.06",
                               "-q", timeout=budget.seconds(30))
    except subprocess.TimeoutExpired:
        code, msg = -1, "hung (killed after 30 s)"
    case("2", "--restart --checkpoint-dt 0 (off)", code, msg, 0)
    code, msg, _ = sphtask("--default-res", 8, "--checkpoint-dt", "1e-300", "-q", "-o", os.path.join(TMP, "out_ck2"),
                           timeout=budget.seconds(30))
    case("2", "--checkpoint-dt 1e-300", code, msg, 2, "Restarts:delta_time")


# ---- 3: a full disk, a file-size limit -----------------------------------------------------------

def item3():
    out = os.path.join(TMP, "out_fsize")
    sphtask("--default-res", 8, "-q", "-o", out)  # an earlier run's results
    before = {f: os.path.getsize(os.path.join(out, f)) for f in files(out, "snapshot_*")}
    # A snapshot of 2,304 particles is ~265 KB: a 100 KB limit stops the first one.
    code, msg, _ = sphtask("--default-res", 8, "-q", "-o", out, limits={resource.RLIMIT_FSIZE: 100 * 1024})
    after = {f: os.path.getsize(os.path.join(out, f)) for f in files(out, "snapshot_*")}
    case("3", "ulimit -f 100 KB: the first snapshot", code, msg, 4, "snapshot_0000.hdf5",
         [("a .tmp was left", not files(out, "*.tmp")), (f"the earlier run's snapshots changed: {after}", after == before)])
    # Checkpoints (~30 doubles per particle) are larger than snapshots (~14): 400 KB lets snapshots through.
    out = os.path.join(TMP, "out_fsize_ck")
    code, msg, _ = sphtask("--default-res", 8, "--checkpoint-dt", "0.05", "-q", "-o", out,
                           limits={resource.RLIMIT_FSIZE: 400 * 1024})
    case("3", "ulimit -f 400 KB: a checkpoint", code, msg, 4, "checkpoint_",
         [("a .tmp was left", not files(os.path.join(out, "restart"), "*.tmp") and not files(out, "*.tmp")),
          ("the first snapshot is missing", files(out, "snapshot_0000.hdf5"))])


# ---- 4: threads that cannot start -----------------------------------------------------------------

def item4():
    if os.environ.get("SPHTASK_SANITIZER"):
        # A sanitizer's shadow memory alone needs more address space than the limit tested.
        ROWS.append(("4", "-t 1000 under a 2 GiB address-space limit", "-", "not run under a sanitizer"))
        return
    code, msg, _ = sphtask("--default-res", 8, "-t", "1000", "-q", "-o", os.path.join(TMP, "out_t1000"),
                           limits={resource.RLIMIT_AS: 2 << 30})
    case("4", "-t 1000 under a 2 GiB address-space limit", code, msg, 2, "cannot start 1000 threads")


# ---- 5: damaged checkpoints -----------------------------------------------------------------------

def item5():
    out = os.path.join(TMP, "out_damaged")
    sphtask("--default-res", 8, "--t-end", "0.04", "--checkpoint-dt", "0.01", "-q", "-o", out)
    kept = files(os.path.join(out, "restart"), "checkpoint_*")

    def restart_with(edit, keep_previous=False):
        """A copy of the run whose newest checkpoint is edited (the previous one removed unless kept)."""
        copy = os.path.join(TMP, "out_damaged_%d" % len(ROWS))
        shutil.copytree(out, copy)
        ck = os.path.join(copy, "restart")
        if not keep_previous:
            os.remove(os.path.join(ck, kept[0]))
        edit(os.path.join(ck, kept[-1]))
        return sphtask("--restart", ck, "--t-end", "0.05", "-q")

    def blob(name, change):
        def edit(path):
            with h5py.File(path, "r+") as f:
                g = f["Checkpoint"]
                g[name][...] = change(g[name][...])
        return edit

    def ranges(r):
        r = r.copy()
        r[len(r) // 2] = 4000000000
        return r

    def ids(i):
        i = i.copy()
        i[5] = i[7]
        return i

    def truncate(path):
        with open(path, "r+b") as f:
            f.truncate(os.path.getsize(path) // 2)

    code, msg, _ = restart_with(blob("solver|cell_ranges", ranges))
    case("5", "cell ranges overwritten", code, msg, 2, "cells' particle ranges")
    code, msg, _ = restart_with(blob("particles|id", ids))
    case("5", "two particles given one ID", code, msg, 2, "appears twice")
    code, msg, text = restart_with(truncate, keep_previous=True)
    case("5", "newest checkpoint truncated, the previous one kept", code, msg, 0, None,
         [("no warning naming the previous checkpoint", "continuing from the previous checkpoint" in text)])


# ---- 6: a stop in the last step; an empty --restart -----------------------------------------------

def item6():
    code, msg, _ = sphtask("--restart", "", "-q")
    case("6", "--restart ''", code, msg, 2, "--restart: give the directory")


# ---- 7: an earlier run's results are replaced only when this run is sure to start -------------------

def item7():
    out = os.path.join(TMP, "out_replace")
    sphtask("--default-res", 8, "-q", "-o", out)
    before = files(out, "snapshot_*")
    code, msg, _ = sphtask("--default-res", 8, "-q", "-o", out, "-P", "Restarts:subdir=/proc/no/such/dir",
                           "--checkpoint-dt", "0.05")
    case("7", "checkpoint directory cannot be created", code, msg, 4, "/proc/no/such/dir",
         [("the earlier run's snapshots are gone", files(out, "snapshot_*") == before)])
    open(os.path.join(out, ".sphtask_replaced"), "w").close()  # a file where the set-aside directory goes
    code, msg, _ = sphtask("--default-res", 8, "-q", "-o", out)
    case("7", "earlier snapshots cannot be set aside", code, msg, 4, "cannot replace",
         [("the earlier run's snapshots are gone", files(out, "snapshot_*") == before)])
    os.remove(os.path.join(out, ".sphtask_replaced"))


# ---- 8: two runs into one directory -------------------------------------------------------------------

def item8():
    out = os.path.join(TMP, "out_two")
    first = subprocess.Popen([BIN, "--default-res", "12", "--t-end", "5", "-q", "-o", out],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for_first_snapshot(first, out, 10)  # until the first run holds its lock
        code, msg, _ = sphtask("--default-res", 8, "-q", "-o", out)
    finally:
        first.kill()
        first.wait()
    case("8", "a second run into a directory in use", code, msg, 4, f"pid {first.pid}")


# ---- 9: restarts ----------------------------------------------------------------------------------

def item9():
    out = os.path.join(TMP, "out_restart")
    sphtask("--default-res", 8, "--t-end", "0.04", "--checkpoint-dt", "0.01", "-q", "-o", out)
    ck = os.path.join(out, "restart")
    code, msg, _ = sphtask("--restart", ck, "--cfl", "0.2", "-q")
    case("9", "--restart --cfl 0.2", code, msg, 2, "SPH:CFL_condition cannot change")
    code, msg, _ = sphtask("--restart", ck, "-i", os.path.join(out, "snapshot_0000.hdf5"), "-q")
    case("9", "--restart -i IC", code, msg, 2, "cannot be given with it")
    # A copy of the run directory continues in the copy.
    copy = os.path.join(TMP, "out_restart_copy")
    shutil.copytree(out, copy)
    original = {f: os.path.getmtime(os.path.join(out, f)) for f in files(out)}
    code, msg, _ = sphtask("--restart", os.path.join(copy, "restart"), "--t-end", "0.06", "-q")
    case("9", "a copied run directory", code, msg, 0, None,
         [("the original changed", {f: os.path.getmtime(os.path.join(out, f)) for f in files(out)} == original),
          ("no new snapshot in the copy", len(files(copy, "snapshot_*")) == 3)])
    # Extending a finished run to a later end: new snapshots after the old final one.
    final = snapshot_time(os.path.join(copy, "snapshot_0001.hdf5"))
    case("9", "the extended run kept its first final snapshot", 0, "", 0, None,
         [(f"snapshot_0001 is now at t = {final}", abs(final - 0.04) < 1e-12),
          ("snapshot_0002 is not at t = 0.06", abs(snapshot_time(os.path.join(copy, "snapshot_0002.hdf5")) - 0.06) < 1e-12)])
    # A checkpoint of another run placed among this run's.
    other = os.path.join(TMP, "out_other")
    sphtask("--default-res", 8, "--t-end", "0.03", "--checkpoint-dt", "0.01", "-q", "-o", other)
    foreign = files(os.path.join(other, "restart"), "checkpoint_*")[-1]
    shutil.copy(os.path.join(other, "restart", foreign), os.path.join(ck, "checkpoint_9999999999.hdf5"))
    code, msg, _ = sphtask("--restart", ck, "--t-end", "0.05", "-q")
    case("9", "another run's checkpoint in the folder", code, msg, 2, "another run")
    os.remove(os.path.join(ck, "checkpoint_9999999999.hdf5"))
    # --steps counts from the restart; a new --snapshot-dt is honoured.
    code, msg, text = sphtask("--restart", ck, "--steps", "5", "--t-end", "1")
    case("9", "--restart --steps 5", code, msg, 0, None, [("did not run 5 steps", "done: 5 steps" in text)])
    code, msg, _ = sphtask("--restart", ck, "--t-end", "0.08", "--snapshot-dt", "0.01", "-q")
    times = [snapshot_time(os.path.join(out, f)) for f in files(out, "snapshot_*")]
    case("9", "--restart --snapshot-dt 0.01", code, msg, 0, None,
         [(f"intermediate snapshots missing: {times}", any(abs(t - 0.07) < 1e-9 for t in times))])


# ---- 10: absurd output counts ----------------------------------------------------------------------

def item10():
    code, msg, _ = sphtask("--default-res", 8, "--snapshot-dt", "1e-12", "-q", "-o", os.path.join(TMP, "out_many"))
    case("10", "--snapshot-dt 1e-12", code, msg, 2, "asks for 1e+11 snapshots")
    code, msg, text = sphtask("--default-res", 8, "--snapshot-dt", "2e-5", "--t-end", "0.1", "--steps", "1", "-q",
                              "-o", os.path.join(TMP, "out_many2"))
    case("10", "--snapshot-dt 2e-5 (5000 snapshots)", code, msg, 0, None,
         [("no warning with the count", "asks for 4999 snapshots" in text or "asks for 5000 snapshots" in text)])


# ---- 11: files synced to disk before and after the rename -------------------------------------------

def item11():
    if not shutil.which("strace"):
        ROWS.append(("11", "fsync (needs strace)", "-", "strace not installed"))
        if not REPORT:
            PROBLEMS.append("11: strace is not installed (tools/bootstrap installs it)")
        return
    out = os.path.join(TMP, "out_sync")
    # (LeakSanitizer cannot run under ptrace.)
    env = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") + ":detect_leaks=0")
    r = subprocess.run(["strace", "-f", "-e", "trace=fsync,rename,openat", BIN, "--default-res", "8", "--steps", "1",
                        "-q", "-o", out], capture_output=True, text=True, timeout=budget.seconds(60), env=env)
    trace = r.stderr
    i_rename = trace.find('snapshot_0000.hdf5.tmp", "')
    i_sync = trace.rfind("fsync(", 0, i_rename)
    synced_dir = "fsync(" in trace[i_rename:]
    case("11", "snapshot synced, renamed, directory synced", r.returncode, "", 0, None,
         [("no fsync before the rename", i_sync >= 0), ("no fsync after the rename", synced_dir),
          ("no rename", i_rename >= 0)])


# ---- 12: input problems said as such ------------------------------------------------------------------

def item12():
    common = ("--default-res", 8, "-q", "-o", os.path.join(TMP, "out_12"))
    for args, text, label in ((("--eta", "100"), "asks for", "--eta 100"),
                              (("--eta", "0.3"), "neighbours", "--eta 0.3"),
                              (("--h-tolerance", "1e-300"), "SPH:h_tolerance", "--h-tolerance 1e-300"),
                              (("--alpha", "1e6"), "SPH:viscosity_alpha", "--alpha 1e6"),
                              (("--t-end", "nan"), "not a number", "--t-end nan")):
        code, msg, _ = sphtask(*common, *args)
        case("12", label, code, msg, 2, text)
    code, msg, _ = sphtask("--default-res", 0, "-q")
    case("12", "--default-res 0", code, msg, 2, "--default-res")
    loop = os.path.join(TMP, "loop.hdf5")
    os.symlink(loop, loop)
    code, msg, _ = sphtask("-i", loop, "--t-end", "1", "-q")
    case("12", "a symbolic link to itself", code, msg, 2, "symbolic links")
    fast = box_ic("fast", extra=lambda f: f["PartType0/Velocities"].__setitem__(Ellipsis, 1e4))
    code, msg, _ = sphtask("-i", fast, "--t-end", "1", "--steps", "5", "-q", "-o", os.path.join(TMP, "out_fast"))
    case("12", "a uniform flow at v = 1e4", code, msg, 3, "particles can move")

    def with_dark_matter(f):
        n = f["Header"].attrs["NumPart_Total"].copy()
        n[1] = 100
        f["Header"].attrs["NumPart_Total"] = n
        f["Header"].attrs["NumPart_ThisFile"] = n
        f.create_dataset("PartType1/Coordinates", data=np.full((100, 3), 0.5))
    code, msg, text = sphtask("-i", box_ic("dm", extra=with_dark_matter), "--steps", "1", "--t-end", "1", "-q",
                              "-o", os.path.join(TMP, "out_dm"))
    case("12", "PartType1 particles in the IC", code, msg, 0, None,
         [("no warning naming them", "100 particles of types 1-5" in text)])


# ---- 13: a stale failed snapshot; /Parameters --------------------------------------------------------------

def item13():
    out = os.path.join(TMP, "out_stale")
    os.makedirs(out)
    open(os.path.join(out, "snapshot_failed.hdf5"), "w").close()
    code, msg, _ = sphtask("--default-res", 8, "--t-end", "0.02", "-q", "-o", out)
    with h5py.File(os.path.join(out, "snapshot_0001.hdf5")) as f:
        p = f["Parameters"].attrs
        t_end, out_dir = p["TimeIntegration:time_end"], p["Snapshots:output_dir"]
    t_end = t_end.decode() if isinstance(t_end, bytes) else str(t_end)
    out_dir = out_dir.decode() if isinstance(out_dir, bytes) else str(out_dir)
    case("13", "rerun into a folder with a failed snapshot; /Parameters", code, msg, 0, None,
         [("snapshot_failed.hdf5 survived", not files(out, "snapshot_failed.hdf5")),
          (f"/Parameters time_end {t_end}", t_end == "0.02"), (f"/Parameters output_dir {out_dir}", out_dir == f"'{out}'")])


def main():
    global BIN, TMP, REPORT
    args = [a for a in sys.argv[1:] if a != "--report"]
    REPORT = "--report" in sys.argv
    if len(args) != 1:
        sys.exit("usage: reliability.py SPHTASK_BIN [--report]")
    BIN = os.path.abspath(args[0])
    TMP = tempfile.mkdtemp(prefix="sphtask_reliability_")
    t0 = time.time()
    try:
        for item in (item1, item2, item3, item4, item5, item6, item7, item8, item9, item10, item11, item12, item13):
            try:
                item()
            except Exception as e:  # a case that could not even be set up
                ROWS.append((item.__name__, "setup", "-", str(e)))
                PROBLEMS.append(f"{item.__name__}: {type(e).__name__}: {e}")
    finally:
        shutil.rmtree(TMP, ignore_errors=True)
    for item, name, code, msg in ROWS:
        print(f"{item:>5} | {name:<48} | {code!s:>4} | {msg.replace(TMP, 'TMP')[:150]}")
    print(f"total {time.time() - t0:.1f} s")
    if PROBLEMS:
        print("reliability.py: FAIL:\n  " + "\n  ".join(p.replace(TMP, "TMP") for p in PROBLEMS))
        return 1
    print("reliability.py: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
