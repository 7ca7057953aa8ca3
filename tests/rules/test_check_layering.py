#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Runs check_layering.py on small trees: a clean one passes, each rule broken fails."""
import pathlib
import subprocess
import sys
import tempfile

CHECK = sys.argv[1]
CLEAN = {
    "include/boundloc/a.hpp": '#include <array>\n#include <Eigen/Core>\n#include "boundloc/b.hpp"\n',
    "firmware_lib/x/a.cpp": '#include "boundloc/a.hpp"\n#include <cmath>\n',
    "firmware_lib/CMakeLists.txt": "target_link_libraries(boundloc_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:boundloc_flags>)\n",
    "platform/p.cpp": '#include <thread>\n#include <opencv2/core.hpp>\n#include "boundloc/a.hpp"\n',
    "platform/CMakeLists.txt": "target_link_libraries(boundloc_platform PUBLIC boundloc::core)\n",
}
BROKEN = {
    "iostream in the core": ("firmware_lib/x/a.cpp", "#include <iostream>\n"),
    "OpenCV in a public header": ("include/boundloc/a.hpp", "#include <opencv2/core.hpp>\n"),
    "a POSIX header in the core": ("firmware_lib/x/a.cpp", "#include <unistd.h>\n"),
    "a platform header in the core": ("firmware_lib/x/a.cpp", '#include "../../platform/p.hpp"\n'),
    "sim_host in platform": ("platform/p.cpp", '#include "boundloc/sim/arena.hpp"\n'),
    "a library in the core's link": ("firmware_lib/CMakeLists.txt", "target_link_libraries(boundloc_core PUBLIC pthread)\n"),
    "a sim target in platform's link": ("platform/CMakeLists.txt", "target_link_libraries(boundloc_node PRIVATE boundloc_sim_common)\n"),
}


def run(tree):
    with tempfile.TemporaryDirectory() as d:
        for rel, text in tree.items():
            f = pathlib.Path(d) / rel
            f.parent.mkdir(parents=True, exist_ok=True)
            f.write_text(text)
        return subprocess.run([sys.executable, CHECK, d], capture_output=True, text=True)


failures = 0
r = run(CLEAN)
if r.returncode != 0:
    print("clean tree rejected:\n" + r.stdout + r.stderr)
    failures += 1
for what, (rel, extra) in BROKEN.items():
    tree = dict(CLEAN)
    tree[rel] = tree[rel] + extra
    r = run(tree)
    if r.returncode != 1:
        print(f"not caught: {what} (exit {r.returncode})\n{r.stdout}")
        failures += 1
    else:
        print(f"caught: {what}: {r.stdout.splitlines()[0]}")
print(f"{1 + len(BROKEN) - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
