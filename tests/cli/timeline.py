#!/usr/bin/python3
"""--timeline and --dump-graph end to end, and tools/plot_timeline on their output.

usage: timeline.py SPHTASK_BIN

Runs the built-in Sod tube at --default-res 12 for 3 steps on 2 threads, recording steps 2:3, with
--dump-graph, then tools/plot_timeline on each recorded step. Asserts:
  - the graph was built once, so the DOT file is the graph of every recorded step;
  - the CSV has exactly one row per DOT node (node indices 0 .. n-1, each once) per recorded step;
  - the edges file holds the DOT file's edges (the same set) for the steps' graph number;
  - every row has t1 >= t0 and a thread index in [0, 2);
  - for every edge the successor started no earlier than its predecessor ended, in every step;
  - plot_timeline exits 0, prints "critical path X ms" with max node duration <= X <= the step's
    span (last end - first start), reports no violated edge, prints a "summary:" line and writes
    the PNG; without the edges file it still runs and says the critical path was skipped.
"""
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import budget  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PLOT = os.path.normpath(os.path.join(HERE, "..", "..", "tools", "plot_timeline"))
THREADS = 2
STEPS = (2, 3)


def fail(msg):
    sys.exit(f"timeline.py: FAIL: {msg}")


def run(cmd, timeout=60):
    timeout = budget.seconds(timeout)
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if res.returncode != 0:
        fail(f"{' '.join(cmd)} exited {res.returncode}: {res.stderr.strip()}")
    return res.stdout


def read_dot(path):
    nodes, edges = set(), set()
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*n(\d+)\s*->\s*n(\d+)\s*;", line)
            if m:
                edges.add((int(m.group(1)), int(m.group(2))))
                continue
            m = re.match(r"\s*n(\d+)\s*\[", line)
            if m:
                nodes.add(int(m.group(1)))
    return nodes, edges


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: timeline.py SPHTASK_BIN")
    binary = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="sphtask_timeline_")
    try:
        tl, dot = os.path.join(tmp, "tl.csv"), os.path.join(tmp, "graph.dot")
        out = run([binary, "--default-res", "12", "--steps", str(STEPS[1]), "-t", str(THREADS), "-o",
                   os.path.join(tmp, "out"), "--timeline", tl, "--timeline-steps", f"{STEPS[0]}:{STEPS[1]}",
                   "--dump-graph", dot])
        if not re.search(r"built 1 time\(s\)", out):
            fail("the graph was rebuilt during the run; the DOT file would not be the recorded steps' graph")
        dot_nodes, dot_edges = read_dot(dot)
        n = len(dot_nodes)
        if n == 0 or dot_nodes != set(range(n)):
            fail(f"{dot}: nodes are not 0 .. n-1 ({n} found)")

        rows = defaultdict(list)
        with open(tl) as f:
            for r in csv.DictReader(f):
                rows[int(r["step"])].append(r)
        if sorted(rows) != list(range(STEPS[0], STEPS[1] + 1)):
            fail(f"recorded steps {sorted(rows)}, expected {STEPS[0]}..{STEPS[1]}")
        graphs = {r["graph"] for rs in rows.values() for r in rs}
        if len(graphs) != 1:
            fail(f"rows of several graphs {sorted(graphs)}")
        graph = graphs.pop()

        edges = set()
        with open(tl[:-4] + ".edges.csv") as f:
            for r in csv.DictReader(f):
                if r["graph"] == graph:
                    edges.add((int(r["from"]), int(r["to"])))
        if edges != dot_edges:
            fail(f"edges file: {len(edges)} edges of graph {graph}, DOT: {len(dot_edges)}, "
                 f"{len(edges ^ dot_edges)} differ")

        spans = {}
        for step, rs in rows.items():
            nodes = [int(r["node"]) for r in rs]
            if len(rs) != n or sorted(nodes) != list(range(n)):
                fail(f"step {step}: {len(rs)} rows ({len(set(nodes))} distinct nodes), the DOT graph has {n} nodes")
            t0 = {int(r["node"]): int(r["t0_ns"]) for r in rs}
            t1 = {int(r["node"]): int(r["t1_ns"]) for r in rs}
            for r in rs:
                if int(r["t1_ns"]) < int(r["t0_ns"]):
                    fail(f"step {step} node {r['node']} ({r['kind']}): t1 < t0")
                if not 0 <= int(r["thread"]) < THREADS:
                    fail(f"step {step} node {r['node']}: thread {r['thread']} outside [0, {THREADS})")
            bad = [(u, v) for u, v in edges if t0[v] < t1[u]]
            if bad:
                u, v = bad[0]
                fail(f"step {step}: {len(bad)} edges not respected, e.g. {u} -> {v}: "
                     f"successor started {(t1[u] - t0[v]) * 1e-3:.3f} us before the predecessor ended")
            spans[step] = ((max(t1.values()) - min(t0.values())) * 1e-6,
                           max(t1[k] - t0[k] for k in t0) * 1e-6)

        for step in rows:
            png = os.path.join(tmp, f"step{step}.png")
            text = run([sys.executable, PLOT, tl, "--step", str(step), "-o", png])
            m = re.search(r"^critical path ([0-9.]+) ms", text, re.M)
            if not m:
                fail(f"plot_timeline --step {step}: no 'critical path X ms' line:\n{text}")
            cp = float(m.group(1))
            span, longest = spans[step]
            # printed to 1e-4 ms
            if not longest - 1e-4 <= cp <= span + 1e-4:
                fail(f"step {step}: critical path {cp} ms outside [longest node {longest:.4f}, span {span:.4f}] ms")
            if not re.search(rf"ordering: 0 of {len(edges)} edges violated", text):
                fail(f"step {step}: plot_timeline does not report 0 of {len(edges)} edges violated")
            if not re.search(rf"^summary: step {step} ", text, re.M):
                fail(f"step {step}: no summary line")
            if not os.path.isfile(png) or os.path.getsize(png) < 1000:
                fail(f"{png} not written")
            with open(png, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    fail(f"{png} is not a PNG")
            print(f"step {step}: {n} nodes, span {span:.3f} ms, critical path {cp:.3f} ms")

        # no edges file: still a chart and the tables, the critical path skipped with a note
        lone = os.path.join(tmp, "lone.csv")
        shutil.copy(tl, lone)
        text = run([sys.executable, PLOT, lone, "-o", os.path.join(tmp, "lone.png")])
        if "critical path: skipped" not in text or not os.path.isfile(os.path.join(tmp, "lone.png")):
            fail("without the edges file plot_timeline should skip the critical path with a note and still plot")
        print("timeline.py: OK")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
