#!/usr/bin/python3
"""tools/score.py clump on synthetic snapshots (no sphtask run; fast).

usage: score_clump.py [SPHTASK_BIN]      (the binary is not used: the argument is the CLI tests' convention)

Snapshots in sphtask's layout are written from make_clump.py's IC (--dim 3 --n 8 --contrast 1000):
  - the exact equilibrium (rho as the IC, P = 1, v = 0) scores L1_P = 0, v_rms = v_max = 0, f_in = 1,
    also with the final snapshot's particles in another order (the clump is found by ID);
  - a perturbed final state (P = 1.1 in the clump, |v| = 0.1 c everywhere, the outer half of the clump
    pushed out by 2 R) scores L1_P = 0.1 x the clump's share, v_rms = 0.1, f_in < 1;
  - IDs that do not follow make_clump.py's rule (ambient first) are refused;
  - tools/report's WORK pattern reads sphtask's "work:" summary line.
"""
import importlib.machinery
import importlib.util
import os
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
sys.path.insert(0, TOOLS)
sys.path.insert(0, os.path.join(TOOLS, "ics"))
import make_clump  # noqa: E402
import score  # noqa: E402

GAMMA = 5 / 3


def write(path, t, pos, vel, m, rho, P, u, ids):
    with h5py.File(path, "w") as f:
        h = f.create_group("Header")
        h.attrs["Time"] = [t]
        h.attrs["BoxSize"] = [1.0, 1.0, 1.0]
        h.attrs["Dimension"] = [3]
        g = f.create_group("PartType0")
        for name, a in (("Coordinates", pos), ("Velocities", vel), ("Masses", m), ("Densities", rho),
                        ("Pressures", P), ("InternalEnergies", u), ("ParticleIDs", ids)):
            g.create_dataset(name, data=a)
    return score.read_snapshot(path)


def main():
    problems = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            problems.append(what)

    pos, vel, m, h, u, n_clump, radius = make_clump.clump_ic(3, 8, 1000.0)
    N = len(m)
    n_amb = N - n_clump
    rho = (GAMMA - 1) ** -1 / u  # P = (gamma - 1) rho u = 1
    P = np.ones(N)
    ids = np.arange(1, N + 1, dtype=np.uint64)
    c = np.sqrt(GAMMA)
    with tempfile.TemporaryDirectory() as tmp:
        s0 = write(os.path.join(tmp, "s0.hdf5"), 0.0, pos, vel, m, rho, P, u, ids)
        perm = np.random.default_rng(1).permutation(N)
        s1 = write(os.path.join(tmp, "s1.hdf5"), 0.03, pos[perm], vel[perm], m[perm], rho[perm], P[perm], u[perm],
                   ids[perm])
        r = score.score_clump([s1, s0])
        print(f"equilibrium: {r}")
        check(r["n_ambient"] == n_amb and r["n_clump"] == n_clump, f"clump of {n_clump} particles found by ID")
        check(r["t"] == 0.03 and r["L1_P"] == 0 and r["L1_P_initial"] == 0, "equilibrium: L1_P = 0")
        check(r["v_rms"] == 0 and r["v_max"] == 0 and r["f_in"] == 1, "equilibrium: v_rms = v_max = 0, f_in = 1")
        dx_c = 1.0 / 8 / 1000 ** (1 / 3)
        check(abs(r["R_clump"] - radius) < dx_c, "R_clump within one clump spacing of make_clump.py's radius")

        P2, pos2 = P.copy(), pos.copy()
        P2[n_amb:] = 1.1
        d = pos2[n_amb:] - 0.5
        rr = np.linalg.norm(d, axis=1)
        outer = rr > np.median(rr)
        pos2[n_amb:][outer] = 0.5 + d[outer] * (1 + 2 * radius / rr[outer])[:, None]
        rng = np.random.default_rng(2)
        vel2 = rng.normal(size=(N, 3))
        vel2 *= (0.1 * c / np.linalg.norm(vel2, axis=1))[:, None]
        s2 = write(os.path.join(tmp, "s2.hdf5"), 0.03, pos2, vel2, m, rho, P2, u, ids)
        r = score.score_clump([s0, s2])
        print(f"perturbed: {r}")
        check(abs(r["L1_P"] - 0.1 * n_clump / N) < 1e-12 and abs(r["L1_P_clump"] - 0.1) < 1e-12
              and r["L1_P_ambient"] == 0, "perturbed: L1_P = 0.1 x the clump's share")
        check(abs(r["v_rms"] - 0.1) < 1e-12 and abs(r["v_max"] - 0.1) < 1e-12, "perturbed: v_rms = v_max = 0.1")
        check(abs(r["f_in"] - (1 - outer.mean())) < 1e-12, f"perturbed: f_in = {1 - outer.mean():.3f}")

        bad = ids.copy()
        bad[0], bad[-1] = bad[-1], bad[0]  # a clump particle among the ambient IDs
        s3 = write(os.path.join(tmp, "s3.hdf5"), 0.0, pos, vel, m, rho, P, u, bad)
        try:
            score.score_clump([s3])
            check(False, "IDs against make_clump.py's rule refused")
        except ValueError as e:
            check("make_clump.py" in str(e), f"IDs against make_clump.py's rule refused ({e})")

    loader = importlib.machinery.SourceFileLoader("report", os.path.join(TOOLS, "report"))
    spec = importlib.util.spec_from_loader("report", loader)
    report = importlib.util.module_from_spec(spec)
    loader.exec_module(report)
    w = report.WORK.search("done: ...\nwork: 284076 particle updates, 77056 densities recomputed by the h "
                           "iteration (0.27 per update)\n")
    check(w is not None and w.groups() == ("284076", "77056"), "report reads the work: line")
    print("score_clump: " + ("FAILED: " + "; ".join(problems) if problems else "all passed"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
