#!/usr/bin/python3
"""Shared pieces of the IC generators: lattices, the argument parser, gamma parsing, writing.

Conventions (tools/ics/make_*.py): periodic boxes, cell-centred lattices (points at
(i + 0.5) * spacing), h = ETA * local spacing (= eta (m/rho)^(1/d), SWIFT's convention),
IDs 1..N in the order the generator documents, u = P / ((gamma - 1) rho).
"""
import argparse
import os
import sys
from fractions import Fraction

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from swift_ic import write_ic  # noqa: E402

ETA = 1.2348
GAMMA = 5.0 / 3.0


class Parser(argparse.ArgumentParser):
    """argparse with a one-line error ("prog: error: message") and exit status 2."""

    def __init__(self, doc, **kw):
        super().__init__(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter, **kw)

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(2)


def parse_gamma(s):
    try:
        g = float(Fraction(s))
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"not a number: {s!r}")
    if g <= 1:
        raise argparse.ArgumentTypeError(f"gamma must be > 1, got {s}")
    return g


def positive_float(s):
    try:
        x = float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {s!r}")
    if not x > 0 or not np.isfinite(x):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {s}")
    return x


def lattice(counts, spacings, origin=None):
    """Cell-centred lattice: counts[k] points along axis k at origin[k] + (i + 0.5) * spacings[k].
    Returns (N, 3) positions, first axis slowest; unused axes are 0."""
    counts = list(counts)
    spacings = np.broadcast_to(np.asarray(spacings, float), (len(counts),))
    origin = np.zeros(len(counts)) if origin is None else np.asarray(origin, float)
    axes = [origin[k] + (np.arange(c) + 0.5) * spacings[k] for k, c in enumerate(counts)]
    grids = np.meshgrid(*axes, indexing="ij")
    pos = np.zeros((grids[0].size, 3))
    for k, g in enumerate(grids):
        pos[:, k] = g.ravel()
    return pos


def add_output(ap):
    ap.add_argument("-o", "--output", required=True, help="output HDF5 file")


def write(prog, path, pos, vel, mass, h, u, box, dim):
    """write_ic with IDs 1..N; exits with a one-line error on failure; prints the count."""
    try:
        n = write_ic(path, pos, vel, mass, h, u, None, box, dim)
    except (ValueError, OSError) as e:
        sys.exit(f"{prog}: error: {e}")
    print(f"{n} particles -> {path}")
    return n
