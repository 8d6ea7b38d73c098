#!/usr/bin/python3
"""tools/scaling's predicted speedups: the list scheduler on hand-built DAGs, and --predict on a
recorded timeline.

usage: scaling_predict.py SPHTASK_BIN

Asserts:
  - list_schedule's makespans on DAGs with known answers: a chain (T_P = the sum for every P),
    n independent equal nodes (T_P = ceil(n/P) d), a fork-join diamond, a case where the
    bottom-level priority beats index order, a zero-duration node that still orders its
    neighbours; a cycle is an error;
  - on the built-in Sod tube recorded at 1 thread (--default-res 8, 3 steps): per step and P in
    1..64, T_1 = work (the CSV's durations summed), max(work/P, cp) <= T_P <= work/P + cp (checked
    inside predict_dag), cp = tools/plot_timeline's critical path; a node left out of the CSV
    counts as unrecorded and the bounds still hold;
  - `scaling --predict FILE -o DIR` exits 0, prints the table and writes DIR/scaling.md with rows
    P = 1, 2, ..., 64 (speedup 1.00 at P = 1); --predict-steps picks steps;
  - a missing file, a header-only CSV and a missing edges file: exit 1 and one "scaling: error:"
    line;
  - --predict-from-run on a tiny box adds the "Predicted from a 1-thread timeline" section.
"""
import csv
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import types

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
SCALING = os.path.join(TOOLS, "scaling")


def fail(msg):
    sys.exit(f"scaling_predict.py: FAIL: {msg}")


def load(path, name):
    """A tool without a .py suffix as a module (no bytecode written beside it)."""
    mod = types.ModuleType(name)
    mod.__file__ = path
    with open(path) as f:
        exec(compile(f.read(), path, "exec"), mod.__dict__)
    return mod


def run(cmd, expect=0, timeout=60):
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=budget.seconds(timeout))
    if res.returncode != expect:
        fail(f"{' '.join(cmd)} exited {res.returncode}, expected {expect}: {res.stderr.strip()}")
    return res


def check_dags(sc):
    def T(dur, edges, Ps):
        dag = sc.make_dag(len(dur), dur, [u for u, _ in edges], [v for _, v in edges])
        return sc.predict_dag(dag, Ps)       # asserts T_1 = work and both bounds

    Ps = list(range(1, 13))
    chain = [3, 1, 4, 1, 5]
    got = T(chain, [(i, i + 1) for i in range(4)], Ps)
    if any(got[P] != 14 for P in Ps):
        fail(f"chain: {got}, expected 14 for every P")
    got = T([7] * 10, [], Ps)
    if any(got[P] != math.ceil(10 / P) * 7 for P in Ps):
        fail(f"10 independent nodes of 7: {got}")
    # diamond 0 -> {1, 2} -> 3: one worker does all (11), two run the branches side by side
    got = T([2, 3, 5, 1], [(0, 1), (0, 2), (1, 3), (2, 3)], Ps)
    if got[1] != 11 or any(got[P] != 8 for P in Ps[1:]):
        fail(f"diamond: {got}, expected 11 then 8")
    # 0, 1 (1 each) and 2 -> 3 (1, 10) on 2 workers: 2 first (bottom level 11) gives 11; index
    # order (0, 1 first) would give 12
    got = T([1, 1, 1, 10], [(2, 3)], [2])
    if got[2] != 11:
        fail(f"priority: T_2 = {got[2]}, expected 11 (the longest path first)")
    # 0 (5) -> 1 (0, unrecorded) -> 2 (5), and 3 (5) alone: 2 waits for 0 through 1
    got = T([5, 0, 5, 5], [(0, 1), (1, 2)], [1, 2, 3])
    if got != {1: 15, 2: 10, 3: 10}:
        fail(f"zero-duration link: {got}, expected {{1: 15, 2: 10, 3: 10}}")
    try:
        sc.make_dag(3, [1, 1, 1], [0, 1, 2], [1, 2, 0])
        fail("a cycle was not refused")
    except sc.Error as e:
        if "cycle" not in str(e):
            fail(f"cycle: unexpected message {e}")
    print("hand-built DAGs: OK")


def check_recorded(sc, pt, tl, tmp):
    durs = {}
    with open(tl) as f:
        for r in csv.DictReader(f):
            durs[int(r["step"])] = durs.get(int(r["step"]), 0) + int(r["t1_ns"]) - int(r["t0_ns"])
    pred = sc.predict_timeline(tl)
    if pred["steps"] != [1, 2, 3]:
        fail(f"predicted steps {pred['steps']}, expected [1, 2, 3]")
    for r in pred["per_step"]:
        if r["T"][1] != durs[r["step"]] or r["work"] != durs[r["step"]]:
            fail(f"step {r['step']}: T_1 {r['T'][1]} ns, work {r['work']} ns, the CSV's sum {durs[r['step']]} ns")
        d = pt.read_step(tl, r["step"])
        (src, dst), _ = pt.read_edges(pt.edges_path_of(tl), d["graph_id"])
        w = [0.0] * r["nodes"]
        for v, a, b in zip(d["node"].tolist(), d["t0_ns"].tolist(), d["t1_ns"].tolist()):
            w[v] = (b - a) * 1e-6
        cp, _ = pt.critical_path(r["nodes"], np.array(w), src, dst)
        if abs(cp - r["cp"] * 1e-6) > 1e-9 * max(cp, 1.0):
            fail(f"step {r['step']}: cp {r['cp'] * 1e-6} ms, plot_timeline's critical path {cp} ms")
        if r["unrecorded"]:
            fail(f"step {r['step']}: {r['unrecorded']} nodes unrecorded in a full recording")
    # one node of step 3 left out (not the first or last): it weighs 0, the bounds still hold
    gap = os.path.join(tmp, "gap.csv")
    shutil.copy(pt.edges_path_of(tl), pt.edges_path_of(gap))
    with open(tl) as f, open(gap, "w") as g:
        lines = f.read().splitlines()
        rows3 = [i for i, ln in enumerate(lines) if ln.startswith("3,")]
        drop = rows3[len(rows3) // 2]
        g.write("\n".join(ln for i, ln in enumerate(lines) if i != drop) + "\n")
    pred = sc.predict_timeline(gap, (3, 3))
    if [r["unrecorded"] for r in pred["per_step"]] != [1]:
        fail(f"a dropped row: unrecorded {[r['unrecorded'] for r in pred['per_step']]}, expected [1]")
    print("recorded timeline: bounds, T_1 = work, cp = plot_timeline's: OK")


def table_rows(text):
    return [re.split(r"\s*\|\s*", ln.strip("| ")) for ln in text.splitlines() if re.match(r"\| \d+ \|", ln)]


def check_cli(binary, tl, tmp):
    out = os.path.join(tmp, "pred")
    res = run([sys.executable, SCALING, "--predict", tl, "-o", out])
    if "upper bound" not in res.stdout or not re.search(r"^\s+64\s", res.stdout, re.M):
        fail(f"--predict: no table printed:\n{res.stdout}")
    with open(os.path.join(out, "scaling.md")) as f:
        rows = table_rows(f.read())
    if [int(r[0]) for r in rows] != [1, 2, 4, 8, 16, 32, 64] or rows[0][2] != "1.00":
        fail(f"scaling.md: table rows {rows}")
    res = run([sys.executable, SCALING, "--predict", tl, "--predict-steps", "2:3", "-o", out])
    if "(steps 2..3," not in res.stdout:
        fail(f"--predict-steps 2:3 not taken:\n{res.stdout}")

    empty = os.path.join(tmp, "empty.csv")
    with open(tl) as f, open(empty, "w") as g:
        g.write(f.readline())
    shutil.copy(tl[:-4] + ".edges.csv", empty[:-4] + ".edges.csv")
    lone = os.path.join(tmp, "lone.csv")
    shutil.copy(tl, lone)
    for bad, why in ((os.path.join(tmp, "absent.csv"), "No such file"), (empty, "no rows"), (lone, "no edges file")):
        res = run([sys.executable, SCALING, "--predict", bad, "-o", out], expect=1)
        err = res.stderr.strip().splitlines()
        if len(err) != 1 or not err[0].startswith("scaling: error:") or why not in err[0]:
            fail(f"--predict {bad}: expected one 'scaling: error: ... {why}' line, got {res.stderr!r}")

    fr = os.path.join(tmp, "fromrun")
    run([sys.executable, SCALING, "--predict-from-run", "--threads", "1", "--repeats", "1", "--steps", "2",
         "--n-side", "8", "-o", fr, "--sphtask", binary])
    with open(os.path.join(fr, "scaling.md")) as f:
        text = f.read()
    if "## Predicted from a 1-thread timeline" not in text or len(table_rows(text)) != 1 + 7:
        fail(f"--predict-from-run: scaling.md lacks the measured row and the 7 predicted rows:\n{text}")
    print("scaling --predict / --predict-from-run: OK")


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: scaling_predict.py SPHTASK_BIN")
    binary = sys.argv[1]
    sc = load(SCALING, "scaling")
    pt = load(os.path.join(TOOLS, "plot_timeline"), "plot_timeline")
    check_dags(sc)
    tmp = tempfile.mkdtemp(prefix="sphtask_scaling_predict_")
    try:
        tl = os.path.join(tmp, "tl.csv")
        run([binary, "--default-res", "8", "--steps", "3", "-t", "1", "--timeline", tl, "-o",
             os.path.join(tmp, "out"), "-q"])
        check_recorded(sc, pt, tl, tmp)
        check_cli(binary, tl, tmp)
        print("scaling_predict.py: OK")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
