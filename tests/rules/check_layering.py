#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Checks the layering rules of DESIGN.md on a source tree.

- include/ and firmware_lib/ include only the C++ standard library (minus the
  I/O, thread and OS headers), Eigen and boundloc's own public headers;
- platform/ never includes a sim_host/ header;
- firmware_lib/ targets link nothing but Eigen and each other; platform/
  targets link no sim_host/ target.
Usage: check_layering.py ROOT   (exit 0: clean, 1: violations listed, 2: usage)
"""
import pathlib
import re
import sys

STD = set("""algorithm any array atomic bit bitset cassert cctype cerrno cfenv cfloat charconv
cinttypes climits cmath compare complex concepts cstddef cstdint cstdlib cstring
functional initializer_list iterator limits new numbers numeric optional ratio span
string_view tuple type_traits utility variant version""".split())
# Standard headers that mean I/O, threads, OS services or heap-bound containers
# the flight code must not use.
BANNED = set("""iostream istream ostream fstream sstream cstdio filesystem thread mutex
condition_variable future chrono regex locale ctime csignal memory_resource""".split())
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
SIM_PREFIXES = ("boundloc/sim/", "boundloc/report/", "sim_host/")
SOURCES = (".hpp", ".h", ".cpp", ".cc", ".ipp")


def files(root, sub):
    base = root / sub
    return sorted(p for p in base.rglob("*") if p.suffix in SOURCES) if base.is_dir() else []


def core_violation(path, kind, name):
    if name.startswith("boundloc/"):
        return None
    if name.startswith("Eigen/") or name.startswith("unsupported/Eigen/"):
        return None
    if kind == "<" and name in STD:
        return None
    if kind == '"' and (path.parent / name).exists() and not name.startswith(".."):
        return None  # a private header beside the source
    if kind == "<" and name in BANNED:
        return f"standard header <{name}> (I/O, threads or OS) is not flight code"
    close = ">" if kind == "<" else '"'
    return f"{kind}{name}{close} is outside the standard library, Eigen and boundloc"


def main(argv):
    if len(argv) != 2 or not pathlib.Path(argv[1]).is_dir():
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1]).resolve()
    bad = []
    checked = 0
    for sub in ("include", "firmware_lib"):
        for p in files(root, sub):
            checked += 1
            for m in INCLUDE.finditer(p.read_text(errors="replace")):
                why = core_violation(p, m.group(1), m.group(2))
                if why:
                    bad.append(f"{p.relative_to(root)}: {why}")
    for p in files(root, "platform"):
        checked += 1
        for m in INCLUDE.finditer(p.read_text(errors="replace")):
            if m.group(2).startswith(SIM_PREFIXES):
                bad.append(f"{p.relative_to(root)}: platform/ includes sim_host header {m.group(2)}")
    link = re.compile(r"target_link_libraries\s*\(([^)]*)\)", re.S)
    for sub, allowed in (("firmware_lib", re.compile(r"^(boundloc[\w:]*|Eigen3::Eigen|PUBLIC|PRIVATE|INTERFACE|\$<BUILD_INTERFACE:boundloc_flags>)$")),):
        for cm in sorted((root / sub).rglob("CMakeLists.txt")):
            for m in link.finditer(cm.read_text()):
                for tok in m.group(1).split()[1:]:
                    if tok.startswith("boundloc_sim") or tok.startswith("boundloc_report"):
                        bad.append(f"{cm.relative_to(root)}: links host target {tok}")
                    elif not allowed.match(tok):
                        bad.append(f"{cm.relative_to(root)}: links {tok} (firmware_lib links Eigen only)")
    for cm in sorted((root / "platform").rglob("CMakeLists.txt")):
        for m in link.finditer(cm.read_text()):
            for tok in m.group(1).split()[1:]:
                if tok.startswith(("boundloc_sim", "boundloc_report", "boundloc_replay", "boundloc_mcap")):
                    bad.append(f"{cm.relative_to(root)}: platform target links sim_host target {tok}")
    for line in bad:
        print(line)
    print(f"layering: {checked} files checked, {len(bad)} violations")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
