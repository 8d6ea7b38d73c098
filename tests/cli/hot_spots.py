#!/usr/bin/python3
"""tools/hot_spots, the sampling profiler, on a real run.

usage: hot_spots.py SPHTASK_BIN

Asserts, on the built-in Sod tube at 1 thread:
  - the tool exits with the run's status (0) and writes the same tables to -o as to stdout;
  - samples: at least half of what the run's CPU time gives at 100 Hz (the slowest kernel tick
    Linux offers, CONFIG_HZ_100: the timer fires at the tick at least), and no more than it gives
    at the 1000 Hz asked for, with a tick's slack;
  - each table's shares are at most 100% in all, and the function table's rows match their counts;
  - the neighbour loops (pair_loop, pair_rows, run_pairs, LeafPairs, gather) hold the largest share
    of the function table and over a third of all samples: SPH's density and force sums are most of
    a step (the timeline of this tube gives the density and force nodes over 70% of the busy time);
  - errors: no command, a missing sampler, a command that cannot start (exit 1, one
    "hot_spots: error:" line); a failing command's status is passed on (sphtask's exit 2).
Skipped (exit 77) in sanitizer builds, which build no sampler: their runtime must load first.
"""
import os
import re
import resource
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.normpath(os.path.join(HERE, "..", "..", "tools", "hot_spots"))


def fail(msg):
    sys.exit(f"hot_spots.py: FAIL: {msg}")


def run(args, **kw):
    return subprocess.run([TOOL] + args, capture_output=True, text=True, **kw)


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def table(text, title):
    """(share %, samples, name) rows of one table."""
    part = text.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0]
    return [(float(m.group(1)), int(m.group(2)), m.group(3))
            for m in re.finditer(r"^\|\s*([\d.]+)% \| (\d+) \| (.*) \|$", part, re.M)]


def main():
    sphtask = os.path.abspath(sys.argv[1])
    if os.environ.get("SPHTASK_SANITIZER"):
        print("skipped: sanitizer builds build no sampler (their runtime must be the first library loaded)")
        sys.exit(77)
    with tempfile.TemporaryDirectory() as tmp:
        scene = [sphtask, "--default-res", "12", "-t", "1", "--steps", "60", "-q"]
        before = children_cpu()
        plain = subprocess.run(scene + ["-o", os.path.join(tmp, "plain")], capture_output=True, text=True)
        cpu = children_cpu() - before
        if plain.returncode != 0:
            fail(f"the scene failed on its own: {plain.stderr}")
        out_file = os.path.join(tmp, "hot.md")
        r = run(["--top", "60", "-o", out_file, "--"] + scene + ["-o", os.path.join(tmp, "run")])
        if r.returncode != 0:
            fail(f"exit {r.returncode}: {r.stderr}")
        with open(out_file) as f:
            if f.read() != r.stdout:
                fail("-o's file differs from what was printed")
        m = re.match(r"# hot_spots: (\d+) samples", r.stdout)
        if not m:
            fail(f"no sample count in the header: {r.stdout[:200]}")
        n = int(m.group(1))
        low, high = 0.5 * 100 * cpu, 1000 * cpu * 1.5 + 10
        print(f"{n} samples in a run of {cpu:.2f} s CPU (bounds {low:.0f}-{high:.0f})")
        if not low <= n <= high:
            fail(f"{n} samples for {cpu:.2f} s of CPU: outside [{low:.0f}, {high:.0f}]")
        for title in ("function", "inlined", "line"):
            rows = table(r.stdout, title)
            if not rows:
                fail(f"empty {title} table")
            if sum(share for share, _, _ in rows) > 100.0 + 0.01 * len(rows):
                fail(f"the {title} table's shares add up to more than 100%")
        functions = table(r.stdout, "function")
        for share, count, name in functions:
            if abs(share - 100.0 * count / n) > 0.006:
                fail(f"row {name}: {share}% is not {count} of {n}")
        loops = [(share, name) for share, _, name in functions
                 if name.startswith(("pair_loop<", "pair_rows<", "run_pairs<", "LeafPairs<", "gather_loop<",
                                     "gather_node<"))]
        print("neighbour loops: " + ", ".join(f"{name} {share:.1f}%" for share, name in loops))
        if not loops or functions[0][2] != loops[0][1]:
            fail(f"the largest entry is {functions[0][2]}, not a neighbour loop")
        if sum(share for share, _ in loops) < 100 / 3:
            fail(f"the neighbour loops hold {sum(s for s, _ in loops):.1f}% of the samples, not over a third")

        def refused(args, what):
            e = run(args)
            lines = e.stderr.strip().splitlines()
            if e.returncode != 1 or len(lines) != 1 or not lines[0].startswith("hot_spots: error:") or what not in lines[0]:
                fail(f"{args}: exit {e.returncode}, stderr {e.stderr!r} (wanted exit 1, one error line naming {what!r})")

        refused([], "no command")
        refused(["--sampler", os.path.join(tmp, "none.so"), "--", sphtask], "none.so")
        refused(["--", os.path.join(tmp, "no_such_program")], "no sampler library")
        missing = os.path.join(os.path.dirname(sphtask), "no_such_program")
        refused(["--", missing], "cannot run")
        bad = run(["--", sphtask, "--no-such-option"])
        if bad.returncode != 2:
            fail(f"a failing command's status was not passed on: exit {bad.returncode}, {bad.stderr!r}")
    print("hot_spots.py: OK")


if __name__ == "__main__":
    main()
