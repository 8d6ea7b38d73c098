#!/usr/bin/python3
"""tools/score.py and tools/plot.py take the adiabatic index from the snapshot (/HydroScheme).

usage: score_gamma.py SPHTASK_BIN

A 1D Sod tube made and run with gamma = 1.4 (make_sod.py --gamma 1.4, -P EoS:gamma=1.4), scored
to t = 0.1 by `score.py sod` without --gamma: the figures must be those of --gamma 1.4, digit for
digit. They must also differ from --gamma 5/3 (the old default) by more than 3x in L1_rho: the
exact solutions for 1.4 and 5/3 put the shock, the contact and the plateaus apart by far more
than a 900-particle tube's SPH error (L1_rho ~2e-3 against the right one), so a scorer that
ignored the snapshot's gamma fails here.
plot.py must draw the same snapshot without --gamma.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
PY = "/usr/bin/python3"


def l1_rho(snapshot, extra):
    res = subprocess.run([PY, os.path.join(TOOLS, "score.py"), "sod", snapshot] + extra, capture_output=True,
                         text=True, timeout=budget.seconds(60))
    m = re.search(r"^L1_rho = (\S+)$", res.stdout, re.M)
    if res.returncode != 0 or not m:
        sys.exit(f"score_gamma.py: score.py sod {' '.join(extra)} failed: {res.stderr.strip()}")
    return m.group(1)


def main():
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_score_gamma_")
    try:
        ic, out = os.path.join(tmp, "sod14.hdf5"), os.path.join(tmp, "run")
        subprocess.run([PY, os.path.join(TOOLS, "ics", "make_sod.py"), "--dim", "1", "--res", "100", "--gamma", "1.4",
                        "-o", ic], check=True, capture_output=True)
        res = subprocess.run([binary, os.path.join(TOOLS, "scenes", "sod_1d.yml"), "-P", f"InitialConditions:file_name={ic}",
                              "-P", "EoS:gamma=1.4", "-t", "2", "-o", out], capture_output=True, text=True,
                             timeout=budget.seconds(120))
        if res.returncode != 0:
            sys.exit(f"score_gamma.py: the gamma 1.4 Sod run failed: {res.stderr.strip()}")
        snap = os.path.join(out, sorted(f for f in os.listdir(out) if f.startswith("snapshot_"))[-1])
        own, given, wrong = l1_rho(snap, []), l1_rho(snap, ["--gamma", "1.4"]), l1_rho(snap, ["--gamma", "5/3"])
        print(f"L1_rho: no --gamma {own}, --gamma 1.4 {given}, --gamma 5/3 {wrong}")
        if own != given:
            sys.exit("score_gamma.py: without --gamma the score is not that of the snapshot's gamma 1.4")
        if not float(wrong) > 3 * float(own):
            sys.exit("score_gamma.py: gamma 5/3 scores as well as 1.4: the test cannot tell them apart")
        png = os.path.join(tmp, "sod.png")
        res = subprocess.run([PY, os.path.join(TOOLS, "plot.py"), "sod", snap, "-o", png], capture_output=True, text=True,
                             timeout=budget.seconds(120))
        if res.returncode != 0 or not os.path.getsize(png) > 0:
            sys.exit(f"score_gamma.py: plot.py sod without --gamma failed: {res.stderr.strip()}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
