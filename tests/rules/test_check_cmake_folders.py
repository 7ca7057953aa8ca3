#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""check_cmake_folders.py passes a clean tree and names each kind of problem."""
import pathlib
import subprocess
import sys
import tempfile


def run(checker, root):
    r = subprocess.run([sys.executable, checker, str(root)], capture_output=True, text=True)
    return r.returncode, r.stdout


def tree(root, files):
    for name, text in files.items():
        p = root / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


def main(argv):
    checker = argv[1]
    clean = {"CMakeLists.txt": "add_subdirectory(a)\n", "a/CMakeLists.txt": "add_subdirectory(b)\nadd_subdirectory(c/d)\n",
             "a/b/CMakeLists.txt": "add_library(b b.cpp)\n", "a/c/d/CMakeLists.txt": "\n",
             "tests/consumer/CMakeLists.txt": "project(consumer)\n"}
    cases = [
        ({}, 0, "0 problems"),
        ({"a/e/CMakeLists.txt": "\n"}, 1, "a/e/CMakeLists.txt is not added by a/CMakeLists.txt"),
        ({"a/b/CMakeLists.txt": "file(GLOB src *.cpp)\n"}, 1, "file(GLOB"),
        ({"a/CMakeLists.txt": "add_subdirectory(b)\n"}, 1, "a/c/d/CMakeLists.txt is not added"),
    ]
    failed = 0
    for extra, want_rc, want_text in cases:
        with tempfile.TemporaryDirectory() as d:
            root = pathlib.Path(d)
            tree(root, {**clean, **extra})
            rc, out = run(checker, root)
            if rc != want_rc or want_text not in out:
                print(f"FAIL: {extra}: rc {rc}, output:\n{out}")
                failed += 1
    print(f"test_check_cmake_folders: {len(cases)} cases, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
