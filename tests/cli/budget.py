"""Time budgets of the CLI tests' runs: what a Release build needs with room to spare, scaled for
sanitizer builds (SPHTASK_SANITIZER, set by ctest there), which run 5-10 times slower."""
import os

SCALE = 8 if os.environ.get("SPHTASK_SANITIZER") else 1


def seconds(release_budget):
    return release_budget * SCALE
