#!/usr/bin/python3
"""Plot a Sod shock-tube snapshot: density, pressure, v_x and entropy A = P / rho^gamma
against x (particles as dots) with the exact solution (line); the same as `tools/plot.py sod`.

The exact line covers the whole periodic tube: the Sod problem at x = 0.5 for
0.25 <= x <= 0.75, and its reversed image at x = 0 = 1 outside; this is exact until the
waves of the two problems meet (t < ~0.19 for gamma 5/3).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot import plot_sod  # noqa: E402
from score import parse_gamma, read_snapshot  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("snapshot")
    ap.add_argument("-o", "--output", required=True, help="output PNG")
    ap.add_argument("--gamma", type=parse_gamma, default=5 / 3, help="adiabatic index (default 5/3)")
    a = ap.parse_args()
    try:
        fig = plot_sod(read_snapshot(a.snapshot), a.gamma)
        fig.tight_layout()
        fig.savefig(a.output, dpi=120)
    except (ValueError, OSError) as e:
        sys.exit(f"plot_sod.py: error: {e}")
    print(a.output)


if __name__ == "__main__":
    main()
