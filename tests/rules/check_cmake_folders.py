#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Checks that CMake lists its subfolders explicitly and leaves none out.

Every folder below ROOT that has a CMakeLists.txt must be named by an
add_subdirectory() of the nearest parent folder that has one (the folders named
in EXEMPT are separate projects built by their own CI stage), and no
CMakeLists.txt may glob for folders or sources (file(GLOB ...)).
Usage: check_cmake_folders.py ROOT   (exit 0: clean, 1: problems listed, 2: usage)
"""
import pathlib
import re
import sys

EXEMPT = {"tests/consumer"}  # the SDK consumer, configured by tests/ci.d/70-sdk.sh
SKIP = {".git", "build", "node_modules"}
ADD = re.compile(r"^\s*add_subdirectory\(\s*([^\s)]+)", re.M)
GLOB = re.compile(r"file\s*\(\s*GLOB", re.I)


def cmake_dirs(root):
    out = []
    for p in sorted(root.rglob("CMakeLists.txt")):
        rel = p.parent.relative_to(root)
        if rel.parts and (rel.parts[0] in SKIP or rel.parts[0].startswith(".")):
            continue
        out.append(rel)
    return out


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1]).resolve()
    dirs = cmake_dirs(root)
    have = set(dirs)
    added = {}
    problems = []
    for d in dirs:
        text = (root / d / "CMakeLists.txt").read_text(encoding="utf-8", errors="replace")
        if GLOB.search(text):
            problems.append(f"{d / 'CMakeLists.txt'}: file(GLOB ...): list the files and folders")
        added[d] = {(d / m).as_posix() for m in ADD.findall(text) if not m.startswith("/") and "$" not in m}
    for d in dirs:
        if not d.parts or d.as_posix() in EXEMPT:
            continue
        parent = d.parent
        while parent not in have and parent.parts:
            parent = parent.parent
        if d.as_posix() not in added.get(parent, set()):
            problems.append(f"{d}/CMakeLists.txt is not added by {parent / 'CMakeLists.txt'} (add_subdirectory({d.relative_to(parent).as_posix()}))")
    for p in problems:
        print(p)
    print(f"check_cmake_folders: {len(dirs)} folders with a CMakeLists.txt, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
