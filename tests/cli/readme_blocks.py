#!/usr/bin/python3
"""The README's C++ code blocks are the programs the build compiles (tools/examples/readme/*.cpp).

usage: readme_blocks.py [SPHTASK_BIN (unused)]

Each ```cpp block of README.md must equal, line for line (trailing blanks aside), one file's
#include lines, a blank line, and the lines between its "// README: from here" and
"// README: to here" markers. The build compiles those files (tools/CMakeLists.txt), so a README
example that no longer matches the public API fails the build, and one edited apart from its file
fails here. A README without a C++ block fails too: this test would check nothing.
"""
import glob
import os
import re
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def readme_blocks():
    text = open(os.path.join(ROOT, "README.md")).read()
    return [b.rstrip("\n").split("\n") for b in re.findall(r"^```cpp\n(.*?)^```", text, re.S | re.M)]


def shown_lines(path):
    lines = open(path).read().split("\n")
    includes = [l for l in lines if l.startswith("#include")]
    try:
        a = next(k for k, l in enumerate(lines) if l.strip() == "// README: from here")
        b = next(k for k, l in enumerate(lines) if l.strip() == "// README: to here")
    except StopIteration:
        sys.exit(f"readme_blocks.py: {path}: no README markers")
    return includes + [""] + lines[a + 1:b]


def main():
    blocks = readme_blocks()
    if not blocks:
        sys.exit("readme_blocks.py: README.md has no ```cpp block")
    files = {p: [l.rstrip() for l in shown_lines(p)] for p in sorted(glob.glob(os.path.join(ROOT, "tools", "examples",
                                                                                            "readme", "*.cpp")))}
    for k, block in enumerate(blocks):
        block = [l.rstrip() for l in block]
        match = [p for p, lines in files.items() if lines == block]
        if not match:
            sys.exit(f"readme_blocks.py: README.md's C++ block {k + 1} (starting {block[0]!r}) is not the text of "
                     f"any tools/examples/readme/*.cpp, which the build compiles")
        print(f"README C++ block {k + 1}: {os.path.relpath(match[0], ROOT)} ({len(block)} lines)")


if __name__ == "__main__":
    main()
